// alight export: a policy file's actor as ONNX (docs/onnx.md), checked after writing.
#include <cstdio>
#include <string>

#include "apps/cli.h"
#include "apps/commands.h"
#include "common/input_error.h"
#include "learning/onnx_export.h"
#include "learning/policy_file.h"

namespace alight::apps {

int RunExport(int argc, char** argv) {
  CLI::App app("Exports a policy's actor (normalisation, layers, tanh output) as an ONNX model (docs/onnx.md).",
               "export");
  std::string policy_path, onnx_path;
  app.add_option("policy", policy_path, "policy file (YAML)")->required();
  app.add_option("--onnx", onnx_path, "ONNX file to write (atomically)")->required();
  if (int rc = ParseArgs(app, argc, argv); rc >= 0) return rc;
  const learning::Policy p = learning::LoadPolicy(policy_path);
  if (p.recurrent())
    throw common::InputError(policy_path + ": memory (gru, " + std::to_string(p.memory.hidden()) +
                             " units): ONNX export takes memoryless actors only");
  learning::ActorExport e;
  e.layers = p.actor.Layers();
  e.obs_mean = p.obs_mean;
  e.obs_scale = p.obs_scale;
  e.obs_clip = p.obs_clip;
  e.producer_note =
      "alight policy " + policy_path + " (observation " + learning::ObservationKindName(p.observation) +
      (p.base.pilot == learning::BasePilot::kNone
           ? std::string()
           : ", base_pilot " + learning::BasePilotName(p.base.pilot) + ": the action times residual_scale " +
                 std::to_string(p.base.residual_scale) + " is a residual to add to its command") +
      ", revision " + p.revision + ")";
  learning::ExportActorOnnx(e, onnx_path);
  const learning::ActorOnnxInfo info = learning::CheckActorOnnx(onnx_path);
  std::printf("export: %s -> %s (opset %d, %d nodes, observation [N, %d] -> action [N, %d]; onnx::checker passed)\n",
              policy_path.c_str(), onnx_path.c_str(), info.opset, info.nodes, info.inputs, info.outputs);
  return kExitOk;
}

}  // namespace alight::apps
