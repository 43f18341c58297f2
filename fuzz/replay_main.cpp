// The driver of a fuzz target in the everyday build (GCC, no libFuzzer): runs the target on
// every file of the corpus folders given, then on `--mutations N` seeded mutations of each
// (bytes flipped, overwritten, inserted, erased or repeated, the input cut short or spliced with
// another corpus file). This is the short run of `make test`; `make fuzz` links the same targets
// with libFuzzer instead. A crash, a failed check or an exception escaping the target ends the
// run with a non-zero status (std::terminate, a signal); the input being run is then written to
// --crash-file from the signal handler, so it can be replayed and added to the corpus.
#include <fcntl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

// The input being run and where to keep it if the run dies (read by the signal handler).
const Bytes* g_current = nullptr;
std::string g_crash_path;

extern "C" void keep_input_and_die(int sig) {
  if (g_current != nullptr && !g_crash_path.empty()) {
    const int fd = ::open(g_crash_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, g_current->data(), g_current->size());
      (void)n;
      ::close(fd);
    }
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

Bytes read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot be read");
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// One to four edits of `in`, drawn from `rng`; `other` is another corpus input to splice from.
Bytes mutate(const Bytes& in, const Bytes& other, std::mt19937_64& rng) {
  Bytes b = in;
  const auto pick = [&](std::size_t n) {  // uniform in [0, n)
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const auto byte = [&] { return static_cast<std::uint8_t>(pick(256)); };
  static constexpr std::uint8_t kInteresting[] = {0x00, 0x01, 0x7f, 0x80, 0xff, '"', '{', '}',
                                                  '[',  ']',  ':',  ',',  '\n', '-', '9', '.'};
  const std::size_t edits = 1 + pick(4);
  for (std::size_t e = 0; e < edits; ++e) {
    const std::size_t at = pick(b.size() + 1);
    switch (pick(8)) {
      case 0:
        if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1U << pick(8));
        break;
      case 1:
        if (!b.empty()) b[pick(b.size())] = byte();
        break;
      case 2:
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at),
                 kInteresting[pick(sizeof kInteresting)]);
        break;
      case 3: {  // erase a run
        const std::size_t n = std::min(b.size() - std::min(at, b.size()), 1 + pick(16));
        b.erase(b.begin() + static_cast<std::ptrdiff_t>(at),
                b.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 4: {  // repeat a run
        if (b.empty()) break;
        const std::size_t from = pick(b.size());
        const std::size_t n = std::min(b.size() - from, 1 + pick(32));
        const Bytes run(b.begin() + static_cast<std::ptrdiff_t>(from),
                        b.begin() + static_cast<std::ptrdiff_t>(from + n));
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), run.begin(), run.end());
        break;
      }
      case 5:  // cut short
        b.resize(at);
        break;
      case 6: {  // splice: this input up to `at`, then the other from a random point
        const std::size_t from = pick(other.size() + 1);
        b.resize(at);
        b.insert(b.end(), other.begin() + static_cast<std::ptrdiff_t>(from), other.end());
        break;
      }
      default:
        if (!b.empty()) b[pick(b.size())] = kInteresting[pick(sizeof kInteresting)];
        break;
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run a fuzz target over its corpus and seeded mutations of it"};
  std::vector<std::string> folders;
  std::size_t mutations = 0;
  std::uint64_t seed = 1;
  std::string crash_file;
  app.add_option("corpus", folders, "corpus folders or files")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("--mutations", mutations, "seeded mutations run per corpus input");
  app.add_option("--seed", seed, "seed of the mutations");
  app.add_option("--crash-file", crash_file, "where the input that failed is kept");
  CLI11_PARSE(app, argc, argv);

  std::vector<fs::path> files;
  for (const auto& f : folders) {
    if (fs::is_directory(f)) {
      for (const auto& e : fs::recursive_directory_iterator(f))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.emplace_back(f);
    }
  }
  std::sort(files.begin(), files.end());  // the same order, so the same mutations, every run
  if (files.empty()) {
    std::cerr << "no corpus files in the folders given\n";
    return 2;
  }
  std::vector<Bytes> corpus;
  corpus.reserve(files.size());
  for (const auto& f : files) corpus.push_back(read_file(f));

  g_crash_path = crash_file;
  for (const int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL})
    std::signal(sig, keep_input_and_die);
  const auto run = [&](const Bytes& input) {
    g_current = &input;
    LLVMFuzzerTestOneInput(input.data(), input.size());
    g_current = nullptr;
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t runs = 0;
  for (const Bytes& input : corpus) {
    run(input);
    ++runs;
  }
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < corpus.size(); ++i)
    for (std::size_t m = 0; m < mutations; ++m) {
      run(mutate(corpus[i], corpus[(i + 1 + m) % corpus.size()], rng));
      ++runs;
    }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << runs << " inputs (" << corpus.size() << " corpus files, " << mutations
            << " mutations each, seed " << seed << ") in " << s
            << " s: " << static_cast<long>(runs / std::max(s, 1e-9)) << " per second, no failure\n";
  return 0;
}
