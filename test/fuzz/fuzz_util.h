// Shared by the libFuzzer harnesses (test/fuzz/*.cpp): the loaders under test
// read files, so each input is written to a per-process scratch directory in
// /dev/shm (tmpfs) first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

namespace vertebra::fuzz {

inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("VERTEBRA_FUZZ_SCRATCH");
    std::string d = std::string(base ? base : "/dev/shm") + "/vertebra-fuzz-" + std::to_string(::getpid());
    std::string cmd = "mkdir -p '" + d + "'";
    if (std::system(cmd.c_str()) != 0) std::abort();
    return d;
  }();
  return dir;
}

inline std::string WriteScratch(const std::string& name, const char* data, std::size_t size) {
  const std::string path = ScratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  return path;
}

}  // namespace vertebra::fuzz
