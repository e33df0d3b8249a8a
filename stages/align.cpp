// gnssguard-align: its registry row (pipeline/stage/stage_registry.cpp) and run function
// (pipeline/stage/run_align_stage.cpp) do the work.
#include "stage/stage_main.hpp"

int main(int argc, char** argv) { return gnssguard::stage_main("align", argc, argv); }
