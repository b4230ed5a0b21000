// The main() of the fuzz targets in an ordinary (GCC, uninstrumented) test build: every input
// file named on the command line, or in a folder named there, goes once through the target's
// LLVMFuzzerTestOneInput, as `fuzzer -runs=0 corpus/` does. ctest runs it on the committed
// corpus (tests/fuzz/corpus/<target>/), so the regression inputs are replayed in every CI run,
// without clang. A crash or abort fails the test; an input that takes longer than
// kSecondsPerInput fails it naming the input (libFuzzer's -timeout).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr unsigned kSecondsPerInput = 10;
char g_current[4096];  // the input being run, for the alarm handler (async-signal-safe write)

void onAlarm(int) {
  static const char msg[] = "replay: timeout: this input ran longer than 10 s: ";
  (void)!::write(2, msg, sizeof msg - 1);
  (void)!::write(2, g_current, std::strlen(g_current));
  (void)!::write(2, "\n", 1);
  ::_exit(1);
}

std::vector<std::filesystem::path> inputsOf(const char* arg) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(arg)) {
    for (const auto& e : std::filesystem::directory_iterator(arg)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
  } else {
    files.emplace_back(arg);
  }
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s INPUT_OR_FOLDER...\n", argv[0]);
    return 2;
  }
  ::signal(SIGALRM, onAlarm);
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    for (const auto& file : inputsOf(argv[i])) {
      std::ifstream in(file, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "replay: cannot read %s\n", file.c_str());
        return 1;
      }
      const std::vector<std::uint8_t> data{std::istreambuf_iterator<char>(in), {}};
      std::snprintf(g_current, sizeof g_current, "%s", file.c_str());
      std::printf("replay: %s (%zu bytes)\n", file.c_str(), data.size());
      std::fflush(stdout);
      ::alarm(kSecondsPerInput);
      LLVMFuzzerTestOneInput(data.data(), data.size());
      ::alarm(0);
      ++count;
    }
  }
  std::printf("replay: %zu inputs, no failure\n", count);
  return count > 0 ? 0 : 1;  // an empty corpus is a mistake in the test, not a pass
}
