// The Python module `alight._alight` (pybind11): the environments, the scenario tools, policy files
// and the evaluator. The Gymnasium classes over it are python/alight/__init__.py's (docs/python.md).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/pilots.h"
#include "apps/rendered_cameras.h"
#include "apps/revision.h"
#include "common/input_error.h"
#include "learning/evaluator.h"
#include "learning/policy_file.h"
#include "python/gym_core.h"
#include "scenarios/scenario_file.h"
#include "scenarios/scenario_spec.h"

namespace py = pybind11;

namespace alight::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

py::dict InfoDict(const EnvInfo& i) {
  py::dict d;
  d["scenario"] = i.scenario;
  d["episode"] = i.episode;
  d["t"] = i.t;
  d["end"] = i.end;
  py::array_t<double> pos(3), vel(3);
  for (int k = 0; k < 3; ++k) {
    pos.mutable_at(k) = i.relative_position[k];
    vel.mutable_at(k) = i.relative_velocity[k];
  }
  d["true_relative_position"] = pos;
  d["true_relative_velocity"] = vel;
  if (i.end != "running") {
    d["touched_down"] = i.touched_down;
    d["success"] = i.success;
    d["target_lost"] = i.target_lost;
    d["touchdown_distance"] = i.touchdown_distance;
    d["vertical_speed"] = i.vertical_speed;
    d["horizontal_speed"] = i.horizontal_speed;
    d["tilt_deg"] = i.tilt_deg;
  }
  return d;
}

py::array_t<float> ToArray(const Eigen::VectorXf& v) {
  py::array_t<float> a(v.size());
  std::copy_n(v.data(), v.size(), a.mutable_data());
  return a;
}

/// A (2,) action from anything numpy turns into floats; raises ValueError on the wrong shape.
Eigen::Vector2f ActionOf(const py::handle& action, int env_index = -1) {
  const FloatArray a = FloatArray::ensure(action);
  if (!a || a.size() != 2)
    throw py::value_error("action must hold 2 numbers (normalised roll, pitch), got " +
                          std::string(py::str(py::repr(action))));
  return CheckedAction(a.data(), env_index);
}

EnvConfig MakeConfig(std::vector<std::string> scenarios, int uav, std::string observation, std::string camera,
                     std::uint64_t seed, std::string base_pilot, float residual_scale, double processing) {
  EnvConfig c;
  c.scenarios = std::move(scenarios);
  c.uav = uav;
  c.observation = std::move(observation);
  c.camera = std::move(camera);
  c.seed = seed;
  c.base_pilot = std::move(base_pilot);
  c.residual_scale = residual_scale;
  c.processing = processing;
  return c;
}

#define ALIGHT_ENV_ARGS                                                                                        \
  py::arg("scenarios"), py::arg("uav") = 0, py::arg("observation") = "scenario", py::arg("camera") = "oracle", \
                        py::arg("seed") = 0, py::arg("base_pilot") = "none", py::arg("residual_scale") = 1.0f, \
                        py::arg("processing_latency") = 0.01

void BindEnv(py::module_& m) {
  py::class_<GymEnv>(m, "_Env")
      .def(py::init([](std::vector<std::string> scenarios, int uav, std::string observation, std::string camera,
                       std::uint64_t seed, std::string base, float scale, double processing) {
             return std::make_unique<GymEnv>(
                 MakeConfig(std::move(scenarios), uav, observation, camera, seed, base, scale, processing));
           }),
           ALIGHT_ENV_ARGS)
      .def_property_readonly("observation_size", &GymEnv::observation_size)
      .def_property_readonly("observation_kind", &GymEnv::observation_kind)
      .def_property_readonly("scenario_count", &GymEnv::scenario_count)
      .def(
          "reset",
          [](GymEnv& e, std::optional<std::uint64_t> seed, std::optional<std::uint64_t> episode,
             std::optional<int> scenario) {
            {
              py::gil_scoped_release release;
              e.Reset(seed, episode, scenario);
            }
            return py::make_tuple(ToArray(e.observation()), InfoDict(e.Info()));
          },
          py::arg("seed") = py::none(), py::arg("episode") = py::none(), py::arg("scenario") = py::none())
      .def(
          "step",
          [](GymEnv& e, const py::handle& action) {
            const Eigen::Vector2f a = ActionOf(action);
            StepResult r;
            {
              py::gil_scoped_release release;
              r = e.Step(a);
            }
            return py::make_tuple(ToArray(e.observation()), r.reward, r.terminated, r.truncated, InfoDict(e.Info()));
          },
          py::arg("action"))
      .def("demo_action", [](GymEnv& e) { return ToArray(e.DemoAction()); })
      .def_property_readonly("done", &GymEnv::done)
      .def("render", [](GymEnv& e) {
        int rows = 0, cols = 0;
        std::vector<std::uint8_t> px;
        {
          py::gil_scoped_release release;
          px = e.Render(&rows, &cols);
        }
        py::array_t<std::uint8_t> a({rows, cols, 3});
        std::copy(px.begin(), px.end(), a.mutable_data());
        return a;
      });
}

void BindVectorEnv(py::module_& m) {
  py::class_<VectorGymEnv>(m, "_VectorEnv")
      .def(py::init([](int n, std::vector<std::string> scenarios, int uav, std::string observation, std::string camera,
                       std::uint64_t seed, std::string base, float scale, double processing, int threads) {
             return std::make_unique<VectorGymEnv>(
                 n, MakeConfig(std::move(scenarios), uav, observation, camera, seed, base, scale, processing), threads);
           }),
           py::arg("num_envs"), ALIGHT_ENV_ARGS, py::arg("threads") = 2)
      .def_property_readonly("num_envs", &VectorGymEnv::size)
      .def_property_readonly("observation_size", &VectorGymEnv::observation_size)
      .def(
          "reset",
          [](VectorGymEnv& v, std::optional<std::uint64_t> seed) {
            py::array_t<float> obs({v.size(), v.observation_size()});
            float* out = obs.mutable_data();
            {
              py::gil_scoped_release release;
              v.Reset(seed, out);
            }
            return obs;
          },
          py::arg("seed") = py::none())
      .def(
          "step",
          [](VectorGymEnv& v, const py::handle& actions) {
            const int n = v.size();
            const FloatArray a = FloatArray::ensure(actions);
            if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 2)
              throw py::value_error("actions must have shape (" + std::to_string(n) + ", 2), got " +
                                    std::string(py::str(py::repr(actions))).substr(0, 120));
            // The results are written once, straight into the arrays returned.
            py::array_t<float> obs({n, v.observation_size()});
            py::array_t<double> rewards(n), state({n, 6});
            py::array_t<bool> terminated(n), truncated(n);
            float* po = obs.mutable_data();
            double *pr = rewards.mutable_data(), *ps = state.mutable_data();
            bool *pt = terminated.mutable_data(), *pu = truncated.mutable_data();
            const float* pa = a.data();
            {
              py::gil_scoped_release release;
              v.Step(pa, po, pr, pt, pu, ps);
            }
            return py::make_tuple(obs, rewards, terminated, truncated, state);
          },
          py::arg("actions"))
      .def("ended", &VectorGymEnv::ended)
      .def("final_observation", [](const VectorGymEnv& v, int i) { return ToArray(v.final_observation(i)); })
      .def("final_info", [](const VectorGymEnv& v, int i) { return InfoDict(v.final_info(i)); })
      .def("info", [](const VectorGymEnv& v, int i) { return InfoDict(v.Info(i)); });
}

/// A policy file as a callable: its actor on an observation vector (of the environment built with the
/// policy's observation and base pilot).
struct PyPolicy {
  std::string path;
  std::shared_ptr<const learning::Policy> policy;
  Eigen::VectorXf state;  ///< a recurrent actor's GRU state (reset() zeroes it)
};

void BindPolicy(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy")
      .def(py::init([](const std::string& path) {
             auto policy = std::make_shared<const learning::Policy>(learning::LoadPolicy(path));
             const Eigen::VectorXf state = Eigen::VectorXf::Zero(policy->memory.hidden());
             return PyPolicy{path, policy, state};
           }),
           py::arg("path"))
      .def("__call__",
           [](PyPolicy& p, const py::handle& obs) {
             const FloatArray a = FloatArray::ensure(obs);
             const long size = p.policy->obs_mean.size();
             if (!a || a.ndim() != 1 || a.size() != size)
               throw py::value_error("observation must have shape (" + std::to_string(size) + ",)");
             const Eigen::Map<const Eigen::VectorXf> x(a.data(), size);
             return ToArray(p.policy->recurrent() ? p.policy->Act(x, &p.state) : p.policy->Act(x));
           })
      .def(
          "reset", [](PyPolicy& p) { p.state.setZero(); },
          "a recurrent policy: forget the episode (call at each episode's start)")
      .def_property_readonly("recurrent", [](const PyPolicy& p) { return p.policy->recurrent(); })
      .def_readonly("path", &PyPolicy::path)
      .def_property_readonly("observation",
                             [](const PyPolicy& p) { return learning::ObservationKindName(p.policy->observation); })
      .def_property_readonly("base_pilot",
                             [](const PyPolicy& p) { return learning::BasePilotName(p.policy->base.pilot); })
      .def_property_readonly("residual_scale", [](const PyPolicy& p) { return p.policy->base.residual_scale; })
      .def_property_readonly("input_size", [](const PyPolicy& p) { return p.policy->obs_mean.size(); })
      .def("__repr__", [](const PyPolicy& p) { return "<alight.Policy " + p.path + ">"; });
}

/// A Python callable as a pilot's actor: called with the observation vector, returns the action.
learning::PilotFactory CallableFactory(py::function fn, const std::string& observation, const std::string& name) {
  const learning::ObservationKind kind = learning::ObservationKindFromName(observation);
  auto shared = std::make_shared<py::function>(std::move(fn));
  return [shared, kind, name](const engine::Scenario& s, int) -> std::unique_ptr<guidance::Pilot> {
    auto actor = [shared](const Eigen::VectorXf& x) {
      py::gil_scoped_acquire gil;
      return ActionOf((*shared)(ToArray(x)));
    };
    return std::make_unique<learning::PolicyPilot>(actor, learning::Resolve(kind, s), learning::BaseSpec{}, s, name);
  };
}

/// evaluate(): `pilots` holds (name, spec-or-callable) pairs; returns the report JSON `alight eval` writes.
std::string Evaluate(const std::vector<std::pair<std::string, py::object>>& pilots,
                     const std::vector<std::string>& scenario_paths, int episodes, std::optional<std::uint64_t> seed,
                     std::uint64_t first_episode, int threads, const std::string& camera,
                     const std::string& observation, double processing) {
  if (episodes < 1) throw py::value_error("episodes (" + std::to_string(episodes) + ") must be 1 or more");
  if (camera != "oracle" && camera != "rendered")
    throw py::value_error("camera (" + camera + ") must be oracle or rendered");
  std::vector<learning::PilotFactory> factories;
  std::vector<std::string> names;
  for (const auto& [name, pilot] : pilots) {
    if (py::isinstance<py::str>(pilot)) {
      const std::string spec = pilot.cast<std::string>();
      factories.push_back(apps::MakePilotFactory(spec));
      names.push_back(name.empty() ? apps::PilotDisplayName(spec) : name);
    } else {
      names.push_back(name.empty() ? "python" : name);
      factories.push_back(CallableFactory(pilot.cast<py::function>(), observation, names.back()));
    }
  }
  learning::EvalOptions options;
  options.episodes = episodes;
  options.seed = seed;
  options.first_episode = first_episode;
  options.threads = camera == "rendered" ? 1 : threads;  // llvmpipe: one renderer at a time (render/gl_lock.h)
  if (camera == "rendered") {
    options.attach = apps::RenderedCameras(processing);
    options.processing_delay = processing;
  }
  std::vector<learning::ScenarioEval> results;
  py::gil_scoped_release release;
  for (const auto& path : scenario_paths) {
    const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
    learning::ScenarioEval se;
    se.scenario_path = path;
    se.scenario_name = std::filesystem::path(path).stem().string();
    se.seed = seed.value_or(spec.seed);
    for (size_t i = 0; i < factories.size(); ++i)
      se.pilots.emplace_back(names[i], learning::Summarise(learning::Evaluate(path, factories[i], options)));
    results.push_back(std::move(se));
  }
  return learning::EvalReportJson(results, episodes, apps::SourceRevision());
}

/// A YAML node as Python objects: maps to dicts, sequences to lists, scalars to int, float, bool or str.
py::object ToPython(const YAML::Node& node) {
  if (node.IsMap()) {
    py::dict d;
    for (const auto& kv : node) d[py::str(kv.first.as<std::string>())] = ToPython(kv.second);
    return d;
  }
  if (node.IsSequence()) {
    py::list l;
    for (const auto& v : node) l.append(ToPython(v));
    return l;
  }
  if (!node.IsScalar()) return py::none();
  const std::string text = node.Scalar();
  long long i = 0;
  double x = 0.0;
  bool b = false;
  if (node.Tag() != "!" && YAML::convert<long long>::decode(node, i)) return py::int_(i);
  if (node.Tag() != "!" && YAML::convert<double>::decode(node, x)) return py::float_(x);
  if (node.Tag() != "!" && YAML::convert<bool>::decode(node, b)) return py::bool_(b);
  return py::str(text);
}

void BindTools(py::module_& m) {
  m.def(
      "load_scenario",
      [](const std::string& path) {
        // The spec with `extends` merged and its distributions in place, as plain Python objects.
        const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
        return ToPython(spec.tree);
      },
      py::arg("path"));
  m.def(
      "check_scenario",
      [](const std::string& path, int draws) {
        const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
        const auto r = scenarios::CheckScenario(spec, draws);
        const auto s = scenarios::ParseScenario(scenarios::Sample(spec, spec.seed, 0));
        py::dict d;
        d["path"] = path;
        d["name"] = s.name;
        d["uavs"] = s.uavs.size();
        d["seed"] = spec.seed;
        d["distributions"] = r.distributions;
        d["corners"] = r.corners;
        d["random"] = r.random;
        return d;
      },
      py::arg("path"), py::arg("draws") = 16);
  m.def(
      "sample_scenario",
      [](const std::string& path, std::optional<std::uint64_t> seed, std::optional<std::uint64_t> episode) {
        const scenarios::ScenarioSpec spec = scenarios::LoadScenarioSpec(path);
        const auto concrete =
            scenarios::Sample(spec, seed.value_or(spec.seed), episode.value_or(scenarios::SpecEpisode(spec)));
        scenarios::ParseScenario(concrete);  // validate before returning it
        return scenarios::EmitConcrete(concrete);
      },
      py::arg("path"), py::arg("seed") = py::none(), py::arg("episode") = py::none());
  m.def("_evaluate", &Evaluate, py::arg("pilots"), py::arg("scenarios"), py::arg("episodes"), py::arg("seed"),
        py::arg("first_episode"), py::arg("threads"), py::arg("camera"), py::arg("observation"),
        py::arg("processing_latency"));
  m.def(
      "_step_without_python",
      [](int n, std::vector<std::string> scenarios, int threads, int steps, std::uint64_t seed) {
        py::gil_scoped_release release;
        return StepWithoutPython(n, MakeConfig(std::move(scenarios), 0, "scenario", "oracle", seed, "none", 1.0f, 0.01),
                                 threads, steps);
      },
      py::arg("num_envs"), py::arg("scenarios"), py::arg("threads"), py::arg("steps"), py::arg("seed") = 0);
  m.def(
      "_cpp_rollout",
      [](std::vector<std::string> scenarios, std::uint64_t seed, std::uint64_t episode, int scenario,
         const std::string& observation) {
        // The C++ environment alone, flying the PID baseline's actions: the parity tests' reference.
        learning::LandingEnv env(scenarios, learning::ObservationKindFromName(observation));
        env.Reset(scenario, seed, episode);
        std::vector<Eigen::VectorXf> obs = {env.observation()};
        std::vector<double> rewards;
        while (!env.done()) {
          rewards.push_back(env.Step(env.DemoAction()).reward);
          obs.push_back(env.observation());
        }
        py::array_t<float> o({static_cast<long>(obs.size()), static_cast<long>(env.observation_size())});
        for (size_t k = 0; k < obs.size(); ++k) std::copy_n(obs[k].data(), obs[k].size(), o.mutable_data(k, 0));
        return py::make_tuple(o, py::array_t<double>(rewards.size(), rewards.data()));
      },
      py::arg("scenarios"), py::arg("seed"), py::arg("episode"), py::arg("scenario") = 0,
      py::arg("observation") = "scenario");
}

}  // namespace
}  // namespace alight::python

PYBIND11_MODULE(_alight, m) {
  m.doc() = "alight's C++ core: environments, scenario tools, policies, evaluation (docs/python.md)";
  // The one-line `FILE:LINE: key (value) rule` errors of bad input files and arguments.
  static py::exception<alight::common::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const alight::common::InputError& e) {
      input_error(e.what());
    }
  });
  alight::python::BindEnv(m);
  alight::python::BindVectorEnv(m);
  alight::python::BindPolicy(m);
  alight::python::BindTools(m);
}
