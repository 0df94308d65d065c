# The repository is self-contained: no file refers to notes, trackers or folders outside it.
articover_add_test(NAME repo_refs_test SOURCES repo_refs_test.cpp)
