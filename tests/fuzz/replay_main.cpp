// Replays a fuzzing corpus through a libFuzzer target without libFuzzer, and holds what the
// target made of each input against the outcomes recorded for the corpus:
//   replay CORPUS_DIR OUTCOMES_FILE            fails on a changed outcome, an exception or a crash
//   replay CORPUS_DIR OUTCOMES_FILE --record   writes the outcomes (after a change meant so)
// Every file of the corpus is one input, in name order. CI runs this with the normal build.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc < 3 || argc > 4 || (argc == 4 && std::string(argv[3]) != "--record")) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR OUTCOMES_FILE [--record]\n", argv[0]);
    return 2;
  }
  const fs::path corpus = argv[1], outcomes = argv[2];
  const bool record = argc == 4;
  if (!fs::is_directory(corpus)) {
    std::fprintf(stderr, "%s: not a corpus directory\n", argv[1]);
    return 2;
  }
  std::map<std::string, std::string> expected;  // file name -> outcome
  if (!record) {
    std::ifstream in(outcomes);
    if (!in) {
      std::fprintf(stderr, "%s: no outcomes file (make one with --record)\n", argv[2]);
      return 2;
    }
    for (std::string line; std::getline(in, line);) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos) expected[line.substr(0, sp)] = line.substr(sp + 1);
    }
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(corpus))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::ostringstream written;
  long bad = 0;
  for (const fs::path& p : files) {
    std::ifstream f(p, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    pushbench::fuzz::outcome().clear();
    std::string got;
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(data.data()), data.size());
      got = pushbench::fuzz::outcome();
    } catch (const std::exception& e) {
      got = std::string("threw ") + e.what();
    } catch (...) {
      got = "threw a non-exception";
    }
    const std::string name = p.filename().string();
    if (record) {
      written << name << " " << got << "\n";
      continue;
    }
    const auto it = expected.find(name);
    const std::string want = it == expected.end() ? "(not recorded)" : it->second;
    if (got != want) {
      if (++bad <= 20)
        std::fprintf(stderr, "%s: %s, recorded %s\n", p.string().c_str(), got.c_str(),
                     want.c_str());
    }
  }
  if (record) {
    std::ofstream(outcomes) << written.str();
    std::printf("recorded %zu outcomes in %s\n", files.size(), argv[2]);
    return files.empty() ? 1 : 0;
  }
  std::printf("replayed %zu inputs, %ld with another outcome than recorded\n", files.size(), bad);
  return files.empty() || bad > 0 ? 1 : 0;  // an empty corpus tests nothing
}
