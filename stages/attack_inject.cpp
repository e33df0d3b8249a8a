// gnssguard-attack-inject: align.h5 + scenarios -> attacks.h5 (spoofed GNSS tracks with their onsets).
#include <fmt/format.h>

#include <iostream>

#include "attack/attack_stage.hpp"
#include "experiment/stage_context.hpp"

int main(int argc, char** argv) {
  using namespace gnssguard;
  return stage_main(
      "attack-inject",
      "Inject spoofing attacks into aligned drives: route (KML/GPX/CSV; naive or at true speed), turn_by_turn,\n"
      "overshoot, stop, start, wrong_turn, jump, drift, rotate, replay, freeze. Scenarios are\n"
      "[[attack-inject.scenario]] tables; a numeric parameter given as a list expands into one scenario per value.\n"
      "Input: --in align.h5.",
      argc, argv, {}, [](const StageArguments& arguments) {
        const StageContext context = make_stage_context(arguments, {"align.h5"});
        const std::vector<ScenarioPlan> plans = read_scenarios(context.section());
        run_attack_inject(context.inputs[0], context.output, plans, context.provenance);
        std::cout << fmt::format("attack-inject: {} scenarios -> {}\n", plans.size(), context.output.string());
      });
}
