# core/: the strict number parser, the strict YAML mapping reader, did-you-mean; and the field
# table of PlannerParams against the manifest, Validate and the `--set` keys it drives.
articover_add_test(NAME core_test SOURCES core_test.cpp LIBS articover_core)
articover_add_test(NAME param_fields_test SOURCES param_fields_test.cpp LIBS articover_experiments)
