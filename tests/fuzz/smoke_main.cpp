// tests/fuzz/smoke_main.cpp — the fixed-count smoke run of a fuzz target without libFuzzer: the
// host suite is built with gcc, which has no libFuzzer, so each fuzz target is also linked with
// this main. It takes libFuzzer's own command line (the one tests/fuzz/CMakeLists.txt gives both):
//
//   fuzz_NAME [-runs=N] [-seed=S] [-max_len=L] [CORPUS_DIR_OR_FILE ...]
//
// and feeds LLVMFuzzerTestOneInput every corpus file once, then N inputs drawn from a generator
// seeded with S (splitmix64, the same sequence on every machine): a third random bytes, a third
// text-like bytes (digits, hex, separators, newlines: the readers are line parsers), and, when
// there is a corpus, a third corpus files with 1 to 4 random edits. Each input is at most L bytes.
// A target reports a finding by aborting; the input that aborted is written to
// smoke-crash-NAME.bin in the working directory first, so `fuzz_NAME smoke-crash-NAME.bin`
// replays it (under the fuzz preset's sanitizers too). Unlike libFuzzer nothing is learnt from
// coverage and nothing is written to the corpus: the fuzz preset does the searching.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

// The input under test, for the abort handler (set before each call).
const std::uint8_t* g_input = nullptr;
std::size_t g_input_size = 0;
char g_crash_path[256] = "smoke-crash.bin";

void save_input_and_die(int sig) {
  const int fd = ::open(g_crash_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    if (g_input_size > 0 && ::write(fd, g_input, g_input_size) < 0) {
    }
    ::close(fd);
  }
  static const char msg[] = "fuzz smoke: the target failed; input saved to ";
  if (::write(2, msg, sizeof msg - 1) < 0 || ::write(2, g_crash_path, std::strlen(g_crash_path)) < 0 ||
      ::write(2, "\n", 1) < 0) {
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform enough in [0, n) for a smoke run (n > 0).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }

 private:
  std::uint64_t state_;
};

bool read_file(const std::string& path, Bytes& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return true;
}

// Every regular file of PATH (a file or a directory, not recursive), in name order.
bool collect(const std::string& path, std::vector<std::string>& files) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  if (!S_ISDIR(st.st_mode)) {
    files.push_back(path);
    return true;
  }
  DIR* dir = ::opendir(path.c_str());
  if (dir == nullptr) return false;
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(dir)) {
    const std::string full = path + "/" + e->d_name;
    if (::stat(full.c_str(), &st) == 0 && S_ISREG(st.st_mode)) names.push_back(full);
  }
  ::closedir(dir);
  std::sort(names.begin(), names.end());
  files.insert(files.end(), names.begin(), names.end());
  return true;
}

void run_one(const Bytes& input) {
  g_input = input.data();
  g_input_size = input.size();
  // libFuzzer never passes a null pointer, not even for an empty input (a vector's data() may be).
  static const std::uint8_t kEmpty = 0;
  LLVMFuzzerTestOneInput(input.empty() ? &kEmpty : input.data(), input.size());
}

Bytes random_bytes(SplitMix64& rng, std::size_t max_len) {
  Bytes b(rng.below(max_len + 1));
  for (auto& c : b) c = static_cast<std::uint8_t>(rng.next());
  return b;
}

Bytes text_bytes(SplitMix64& rng, std::size_t max_len) {
  static const char alphabet[] = "0123456789ABCDEFabcdef0123456789 #.:;,()[]{}|@+-_\"'\t\n\n\r xXrRTtsS";
  Bytes b(rng.below(max_len + 1));
  for (auto& c : b) c = static_cast<std::uint8_t>(alphabet[rng.below(sizeof alphabet - 1)]);
  return b;
}

Bytes edited(SplitMix64& rng, Bytes b, std::size_t max_len) {
  const std::size_t edits = 1 + rng.below(4);
  for (std::size_t i = 0; i < edits; ++i) {
    switch (rng.below(4)) {
      case 0:  // overwrite a byte
        if (!b.empty()) b[rng.below(b.size())] = static_cast<std::uint8_t>(rng.next());
        break;
      case 1:  // insert a byte
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size() + 1)), static_cast<std::uint8_t>(rng.next()));
        break;
      case 2:  // erase a byte
        if (!b.empty()) b.erase(b.begin() + static_cast<std::ptrdiff_t>(rng.below(b.size())));
        break;
      default:  // cut the tail
        b.resize(rng.below(b.size() + 1));
        break;
    }
  }
  if (b.size() > max_len) b.resize(max_len);
  return b;
}

bool option(const char* arg, const char* name, unsigned long long& value) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(arg, name, n) != 0) return false;
  char* end = nullptr;
  value = std::strtoull(arg + n, &end, 10);
  if (end == arg + n || *end != '\0') {
    std::fprintf(stderr, "fuzz smoke: bad number in %s\n", arg);
    std::exit(2);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  unsigned long long runs = 100000, seed = 1, max_len = 256;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (option(argv[i], "-runs=", runs) || option(argv[i], "-seed=", seed) || option(argv[i], "-max_len=", max_len)) {
      continue;
    }
    if (argv[i][0] == '-') {
      std::fprintf(stderr, "fuzz smoke: unknown option %s (takes -runs=N -seed=S -max_len=L)\n", argv[i]);
      return 2;
    }
    if (!collect(argv[i], files)) {
      std::fprintf(stderr, "fuzz smoke: cannot read %s\n", argv[i]);
      return 2;
    }
  }
  std::string name = argv[0];
  name = name.substr(name.find_last_of('/') + 1);
  std::snprintf(g_crash_path, sizeof g_crash_path, "smoke-crash-%s.bin", name.c_str());
  ::signal(SIGABRT, save_input_and_die);
  ::signal(SIGSEGV, save_input_and_die);
  ::signal(SIGFPE, save_input_and_die);

  std::vector<Bytes> corpus;
  for (const auto& f : files) {
    Bytes b;
    if (!read_file(f, b)) {
      std::fprintf(stderr, "fuzz smoke: cannot read %s\n", f.c_str());
      return 2;
    }
    run_one(b);
    corpus.push_back(std::move(b));
  }
  SplitMix64 rng(seed);
  const unsigned kinds = corpus.empty() ? 2 : 3;
  for (unsigned long long i = 0; i < runs; ++i) {
    switch (i % kinds) {
      case 0: run_one(random_bytes(rng, max_len)); break;
      case 1: run_one(text_bytes(rng, max_len)); break;
      default: run_one(edited(rng, corpus[rng.below(corpus.size())], max_len)); break;
    }
  }
  std::printf("Done %llu runs and %zu corpus files (seed %llu, max_len %llu)\n", runs, corpus.size(), seed, max_len);
  return 0;
}
