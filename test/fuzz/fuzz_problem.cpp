// libFuzzer harness: the problem-file loader (LoadProblemFile + Validate) and
// the two YAML files it points to, the gaits file and the height map, each
// parsed from the same bytes. Seeds: config/problems/*.yaml, config/terrains/*.yaml.
#include <string>

#include "fuzz_util.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/terrain/height_map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = vertebra::fuzz::WriteScratch("problem.yaml", reinterpret_cast<const char*>(data), size);
  vertebra::ProblemConfig config;
  const vertebra::Status s = vertebra::LoadProblemFile(path, &config);
  if (s.ok() && !config.Validate().ok()) __builtin_trap();  // a loaded file must be valid
  const std::string text(reinterpret_cast<const char*>(data), size);
  (void)vertebra::GaitLibrary::ParseYaml(text, "gaits.yaml");
  (void)vertebra::HeightMapTerrain::ParseYaml(text, "height_map.yaml");
  return 0;
}
