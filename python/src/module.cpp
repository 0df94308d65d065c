// Python bindings of articover (docs/python.md): experiments::Env as articover.Env, with
// owned numpy arrays and plain dicts. Rendering and simulation run without the GIL; errors
// become Python exceptions with articover's messages (InputError -> ValueError,
// EnvironmentError -> RuntimeError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/env.h"

namespace py = pybind11;
using articover::experiments::Env;
using articover::experiments::EnvAction;
using articover::experiments::EnvOptions;
using articover::experiments::StepRecord;

namespace {

using Targets = std::map<std::string, double>;

// A grid as an owned (height, width) array.
template <typename T>
py::array_t<T> ToNumpy(const articover::gpu::Grid<T>& g) {
  py::array_t<T> a({g.geometry.height, g.geometry.width});
  std::copy(g.data.begin(), g.data.end(), a.mutable_data());
  return a;
}

py::object OrNone(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::none(); }

py::dict ArticulationDict(const articover::World& w, const std::vector<double>& a) {
  py::dict d;
  for (size_t j = 0; j < w.objects.size() && j < a.size(); ++j) d[w.objects[j].name.c_str()] = a[j];
  return d;
}

py::dict Observation(Env& env) {
  const articover::World& w = env.world();
  const articover::WorldState s = env.State();
  py::dict o;
  py::list objects;
  for (const auto& obj : w.objects) objects.append(obj.name);
  int step = 0;
  double coverage = 0.0, of_coverable = NAN, sim_time = 0.0;
  int64_t observed = 0;
  try {
    const auto& r = env.Result();
    if (!r.steps.empty()) {
      const StepRecord& last = r.steps.back();
      step = last.step;
      coverage = last.coverage;
      of_coverable = last.coverage_of_coverable;
      sim_time = last.sim_time_s;
      observed = last.observed_texels;
    }
  } catch (const articover::InputError&) {  // not started: the start state, nothing observed
  }
  o["step"] = step;
  o["coverage"] = coverage;
  o["coverage_of_coverable"] = OrNone(of_coverable);
  o["observed_texels"] = observed;
  o["total_texels"] = w.TotalRoiTexels();
  const int64_t coverable = env.options().coverable_texels;
  o["coverable_texels"] = coverable > 0 ? py::object(py::int_(coverable)) : py::none();
  o["articulation"] = ArticulationDict(w, s.articulation);
  o["objects"] = objects;
  o["base"] = py::make_tuple(s.base.x, s.base.y, s.base.yaw);
  o["camera_height_m"] = s.camera_height_m;
  o["sim_time_s"] = sim_time;
  return o;
}

py::dict StepDict(Env& env, const StepRecord& r, const std::string& stop_reason) {
  const articover::World& w = env.world();
  py::dict d = Observation(env);
  const auto& c = r.plan.chosen;
  d["ig_achieved"] = r.ig_achieved;
  d["ig_confirmed"] = c.ig_confirmed;
  d["cost"] =
      py::dict(py::arg("travel") = c.cost.travel, py::arg("articulation") = c.cost.articulation,
               py::arg("inflation") = c.cost.inflation, py::arg("total") = c.cost.total());
  d["cumulative_cost"] = r.cum_travel_cost + r.cum_articulation_cost + r.cum_inflation_cost;
  d["cost_spent"] = r.cost_spent;
  d["cumulative_spent_cost"] = r.cum_spent_cost;
  d["path_driven_m"] = r.path_driven_m;
  d["blocked"] = r.blocked;
  py::list moves;
  for (const auto& m : r.moves) {
    moves.append(py::dict(py::arg("object") = m.name, py::arg("p_before") = m.p_before,
                          py::arg("p_target") = m.p_target, py::arg("p_achieved") = m.p_achieved,
                          py::arg("reached") = m.reached, py::arg("blocked") = m.blocked,
                          py::arg("blocked_by") = m.blocked_by));
  }
  d["moves"] = moves;
  d["events"] = r.events;
  d["achieved"] = py::dict(
      py::arg("articulation") = ArticulationDict(w, r.achieved.articulation),
      py::arg("base") = py::make_tuple(r.achieved.base.x, r.achieved.base.y, r.achieved.base.yaw),
      py::arg("camera_height_m") = r.achieved.camera_height_m,
      py::arg("camera_yaw_rad") = r.camera_yaw_rad);
  d["done"] = !stop_reason.empty();
  d["stop_reason"] = stop_reason;
  return d;
}

articover::planner::Viewpoint ViewpointOf(const py::handle& v) {
  const auto t = v.cast<std::vector<double>>();
  if (t.size() != 5) {
    throw articover::InputError(
        "", "viewpoint",
        "must be (x, y, z, yaw, pitch), got " + std::to_string(t.size()) + " numbers");
  }
  for (double x : t) {
    if (!std::isfinite(x)) throw articover::InputError("", "viewpoint", "must be finite numbers");
  }
  return {t[0], t[1], t[2], t[3], t[4]};
}

EnvAction ActionOf(const py::dict& a) {
  EnvAction out;
  for (const auto& [k, v] : a) {
    const std::string key = py::str(k);
    if (key == "articulation") {
      if (!v.is_none()) out.articulation = v.cast<Targets>();
    } else if (key == "viewpoint") {
      out.viewpoint = ViewpointOf(v);
    } else if (key == "proposal") {
      out.proposal = v.cast<int64_t>();
    } else {
      throw articover::InputError("", "action." + key,
                                  "unknown key (known: articulation, viewpoint, proposal)");
    }
  }
  if (!a.contains("viewpoint")) throw articover::InputError("", "action", "needs a viewpoint");
  return out;
}

py::dict ActionDict(const EnvAction& a) {
  py::dict d;
  d["articulation"] = a.articulation;
  const auto& v = a.viewpoint;
  d["viewpoint"] = py::make_tuple(v.x_m, v.y_m, v.z_m, v.yaw_rad, v.pitch_rad);
  d["proposal"] = a.proposal;
  return d;
}

Targets TargetsOf(const py::object& o) { return o.is_none() ? Targets{} : o.cast<Targets>(); }

std::unique_ptr<Env> MakeEnv(const std::string& world, uint64_t seed, const py::object& out_dir,
                             const std::string& planner, int max_steps, int max_no_gain_steps,
                             double min_gain_fraction, const std::string& stop,
                             const std::string& variation, bool bound, const py::object& obs_size,
                             const py::object& params, bool progress) {
  EnvOptions o;
  o.world = world;
  o.seed = seed;
  if (!out_dir.is_none()) o.out_dir = py::str(out_dir);
  o.planner_name = planner;
  o.max_steps = max_steps;
  o.max_no_gain_steps = max_no_gain_steps;
  o.min_gain_fraction = min_gain_fraction;
  o.stop = stop;
  o.variation = variation;
  o.bound = bound;
  if (!obs_size.is_none()) {
    const auto wh = obs_size.cast<std::vector<int>>();
    if (wh.size() != 2 || wh[0] <= 0 || wh[1] <= 0 || wh[0] > 8192 || wh[1] > 8192) {
      throw articover::InputError("", "obs_size", "must be (width, height), 1..8192 pixels each");
    }
    o.obs_width_px = wh[0];
    o.obs_height_px = wh[1];
  }
  if (!params.is_none()) {
    for (const auto& [k, v] : params.cast<py::dict>()) {
      std::string value = py::isinstance<py::bool_>(v) ? (v.cast<bool>() ? "true" : "false")
                                                       : std::string(py::str(v));
      o.set.push_back(std::string(py::str(k)) + "=" + value);
    }
  }
  o.progress = progress;
  py::gil_scoped_release release;
  return std::make_unique<Env>(o);
}

// articover's errors as Python's: bad input is a ValueError, a missing GL context a RuntimeError.
void RegisterExceptions() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const articover::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const articover::EnvironmentError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

void BindGrid(py::module_& m) {
  py::class_<articover::gpu::GridGeometry>(m, "Grid")
      .def_property_readonly("origin_m",
                             [](const articover::gpu::GridGeometry& g) {
                               return py::make_tuple(g.origin_m.x(), g.origin_m.y());
                             })
      .def_readonly("resolution_m", &articover::gpu::GridGeometry::resolution_m)
      .def_readonly("width", &articover::gpu::GridGeometry::width)
      .def_readonly("height", &articover::gpu::GridGeometry::height)
      .def("cell_center",
           [](const articover::gpu::GridGeometry& g, int ix, int iy) {
             if (!g.Contains(ix, iy)) throw py::index_error("cell outside the grid");
             const auto c = g.CellCenter(ix, iy);
             return py::make_tuple(c.x(), c.y());
           })
      .def("cell_of",
           [](const articover::gpu::GridGeometry& g, double x, double y) {
             const auto c = g.CellOf({x, y});
             return py::make_tuple(c.x(), c.y());
           })
      .def("__repr__", [](const articover::gpu::GridGeometry& g) {
        return "Grid(" + std::to_string(g.width) + "x" + std::to_string(g.height) + ", " +
               std::to_string(g.resolution_m) + " m)";
      });
}

using EnvClass = py::class_<Env>;

// The episode: construction, reset, step, plan, close (and the context manager), and the
// read-only properties.
void BindEnvEpisode(EnvClass& env) {
  env.def(py::init(&MakeEnv), py::arg("world"), py::arg("seed") = 1,
          py::arg("out_dir") = py::none(), py::arg("planner") = "python", py::arg("max_steps") = 20,
          py::arg("max_no_gain_steps") = 2, py::arg("min_gain_fraction") = 0.001,
          py::arg("stop") = "gain", py::arg("variation") = "none", py::arg("bound") = true,
          py::arg("obs_size") = py::none(), py::arg("params") = py::none(),
          py::arg("progress") = false)
      .def("reset",
           [](Env& e) {
             {
               py::gil_scoped_release r;
               e.Reset();
             }
             return Observation(e);
           })
      .def("observe", [](Env& e) { return Observation(e); })
      .def("step",
           [](Env& e, const py::dict& action) {
             const EnvAction a = ActionOf(action);
             std::string reason;
             const StepRecord* rec = nullptr;
             {
               py::gil_scoped_release r;
               rec = &e.Step(a);
               reason = e.StopReason();
             }
             return StepDict(e, *rec, reason);
           })
      .def("plan",
           [](Env& e, const std::string& planner) -> py::object {
             std::string why;
             std::optional<EnvAction> a;
             {
               py::gil_scoped_release r;
               a = e.Plan(planner, &why);
             }
             if (!a) return py::none();
             return ActionDict(*a);
           })
      .def("stop_reason", [](Env& e) { return e.StopReason(); })
      .def(
          "close",
          [](Env& e, const std::string& reason) {
            py::gil_scoped_release r;
            e.Close(reason);
          },
          py::arg("reason") = "")
      .def_property_readonly("grid", [](const Env& e) { return e.grid(); })
      .def_property_readonly("objects",
                             [](const Env& e) {
                               std::vector<std::string> n;
                               for (const auto& o : e.world().objects) n.push_back(o.name);
                               return n;
                             })
      .def_property_readonly("out_dir", [](const Env& e) { return e.options().out_dir.string(); })
      .def_property_readonly("running", &Env::running)
      .def(
          "__enter__", [](Env& e) -> Env& { return e; }, py::return_value_policy::reference)
      .def("__exit__", [](Env& e, const py::args&) {
        py::gil_scoped_release r;
        e.Close();
      });
}

// The maps and gains of a configuration (planner::Toolkit through Env), as owned numpy arrays.
void BindEnvMaps(EnvClass& env) {
  env.def(
         "costmap",
         [](Env& e, const py::object& art) {
           const Targets t = TargetsOf(art);
           articover::gpu::Grid<uint8_t> g;
           {
             py::gil_scoped_release r;
             g = e.Costmap(t);
           }
           return ToNumpy(g);
         },
         py::arg("articulation") = py::none())
      .def(
          "path_cost",
          [](Env& e, const py::object& art) {
            const Targets t = TargetsOf(art);
            articover::gpu::Grid<float> g;
            {
              py::gil_scoped_release r;
              g = e.PathCost(t);
            }
            return ToNumpy(g);
          },
          py::arg("articulation") = py::none())
      .def(
          "utility_map",
          [](Env& e, const py::object& art) {
            const Targets t = TargetsOf(art);
            articover::gpu::Grid<float> g;
            {
              py::gil_scoped_release r;
              g = e.UtilityMap(t);
            }
            return ToNumpy(g);
          },
          py::arg("articulation") = py::none())
      .def(
          "info_gain",
          [](Env& e, const py::iterable& poses, const py::object& art) {
            std::vector<articover::planner::Viewpoint> vs;
            for (const auto& p : poses) vs.push_back(ViewpointOf(p));
            const Targets t = TargetsOf(art);
            std::vector<int64_t> gains;
            {
              py::gil_scoped_release r;
              gains = e.InfoGain(vs, t);
            }
            py::array_t<int64_t> a(py::ssize_t(gains.size()));
            std::copy(gains.begin(), gains.end(), a.mutable_data());
            return a;
          },
          py::arg("poses"), py::arg("articulation") = py::none());
}

}  // namespace

PYBIND11_MODULE(_articover, m) {
  m.doc() = "articover: closed-loop NBV coverage of articulated scenes (docs/python.md)";
  RegisterExceptions();
  BindGrid(m);
  EnvClass env(m, "Env");
  BindEnvEpisode(env);
  BindEnvMaps(env);
}
