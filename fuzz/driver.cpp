// A seeded mutation loop for the fuzz targets, for compilers without libFuzzer (g++): reads the
// seed files, then feeds the target a fixed number of mutated inputs from a fixed random seed,
// so a run is reproducible. Mutations: bit flips and byte changes, byte insertions and deletions,
// line duplication, deletion and swaps, numbers replaced by awkward values (nan, inf, 1e308,
// 1e-320, -0, huge counts), blanks and '\r' inserted, truncation, and splices of two seeds.
// An input that takes longer than --timeout-ms is a hang: saved and reported (exit 1). A crash,
// an abort or a sanitizer report saves the input being run (--save) from a signal handler or the
// sanitizer's death callback, then stops the process.
//
//   fuzz_<target> [--runs N] [--seed S] [--max-len BYTES] [--timeout-ms MS] [--save FILE]
//                 SEED_FILE_OR_DIR...
//   fuzz_<target> --replay FILE...      (runs the given inputs once each)
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>
#include <csignal>

#include "azimuth/detail/config.hpp"
#include "fuzz_target.hpp"

#if AZIMUTH_ASAN || AZIMUTH_UBSAN
#include <sanitizer/common_interface_defs.h>
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using bytes = std::string;

// The input being run and where to save it if the process dies (written with async-signal-safe
// calls only).
const bytes* current = nullptr;
std::string save_path;

void save_current() {
  if (current == nullptr || save_path.empty()) return;
  const int fd = ::open(save_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return;
  std::size_t done = 0;
  while (done < current->size()) {
    const ssize_t n = ::write(fd, current->data() + done, current->size() - done);
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  constexpr char msg[] = "fuzz: the input that stopped the process is saved (--save)\n";
  (void)!::write(2, msg, sizeof msg - 1);
}

extern "C" void on_alarm(int) {
  constexpr char msg[] = "fuzz: an input ran past the timeout: a hang\n";
  (void)!::write(2, msg, sizeof msg - 1);
  save_current();
  ::_exit(1);
}

extern "C" void on_fatal_signal(int sig) {
  save_current();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const std::string& p, const bytes& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

class mutator {
 public:
  explicit mutator(std::uint64_t seed) : rng_(seed) {}

  /// A mutant of a seed; three times in four of a seed the target accepted (`good`, when any),
  /// so that the mutants reach past the first checks of the reader.
  bytes mutate(const std::vector<bytes>& seeds, const std::vector<std::size_t>& good,
               std::size_t max_len) {
    const bool from_good = !good.empty() && pick(4) != 0;
    bytes b = from_good ? seeds[good[pick(good.size())]] : seeds[pick(seeds.size())];
    const int n = pick(2) == 0 ? 1 : 2 + static_cast<int>(pick(3));  // mostly one change
    for (int k = 0; k < n; ++k) apply(b, seeds);
    if (b.size() > max_len) b.resize(max_len);
    return b;
  }

 private:
  std::mt19937_64 rng_;

  std::size_t pick(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }

  // [begin, end) of the lines of b
  static std::vector<std::pair<std::size_t, std::size_t>> lines(const bytes& b) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    std::size_t s = 0;
    for (std::size_t i = 0; i <= b.size(); ++i)
      if (i == b.size() || b[i] == '\n') {
        out.emplace_back(s, std::min(i + 1, b.size()));
        s = i + 1;
      }
    return out;
  }

  // [begin, end) of the numeric-looking tokens of b
  static std::vector<std::pair<std::size_t, std::size_t>> numbers(const bytes& b) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    auto num = [](char c) {
      return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E' ||
             c == 'D';
    };
    for (std::size_t i = 0; i < b.size();) {
      if (num(b[i]) && (b[i] != 'e' && b[i] != 'E' && b[i] != 'D')) {
        std::size_t j = i;
        while (j < b.size() && num(b[j])) ++j;
        out.emplace_back(i, j);
        i = j;
      } else {
        ++i;
      }
    }
    return out;
  }

  void apply(bytes& b, const std::vector<bytes>& seeds) {
    // clang-format off
    static const char* const awkward[] = {
        "nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e-310", "1e-320", "4.9e-324", "-0",
        "0", "1", "2", "99", "100", "-1", "-99", "180", "-180", "181", "360", "1e9",
        "999999999999", "9223372036854775807", "18446744073709551616", "+", "-", ".", "1D5",
        "0x10", "", "1e", "--1", "0.5", "12345678901234567890.5"};
    // clang-format on
    const std::size_t kind = pick(12);
    switch (kind) {
      case 0:  // bit flip
        if (!b.empty()) b[pick(b.size())] ^= static_cast<char>(1u << pick(8));
        break;
      case 1:  // random printable or control byte
        if (!b.empty()) b[pick(b.size())] = static_cast<char>(pick(128));
        break;
      case 2: {  // insert bytes
        const std::size_t at = pick(b.size() + 1), n = 1 + pick(8);
        bytes ins;
        for (std::size_t i = 0; i < n; ++i)
          ins += static_cast<char>(" \t0123456789.-+eE\r\nx"[pick(20)]);
        b.insert(at, ins);
        break;
      }
      case 3:  // delete a range
        if (!b.empty()) {
          const std::size_t at = pick(b.size());
          b.erase(at, 1 + pick(std::min<std::size_t>(32, b.size() - at)));
        }
        break;
      case 4: {  // duplicate, delete or swap lines
        const auto ls = lines(b);
        if (ls.empty()) break;
        const auto a = ls[pick(ls.size())], c = ls[pick(ls.size())];
        const bytes la = b.substr(a.first, a.second - a.first);
        const std::size_t op = pick(3);
        if (op == 0) {
          b.insert(a.first, la);
        } else if (op == 1) {
          b.erase(a.first, a.second - a.first);
        } else if (a.first < c.first && a.second <= c.first) {
          const bytes lc = b.substr(c.first, c.second - c.first);
          b.replace(c.first, c.second - c.first, la);
          b.replace(a.first, a.second - a.first, lc);
        }
        break;
      }
      case 5:
      case 6: {  // a number replaced by an awkward one (twice as likely: the readers parse numbers)
        const auto ns = numbers(b);
        if (ns.empty()) break;
        const auto t = ns[pick(ns.size())];
        b.replace(t.first, t.second - t.first, awkward[pick(std::size(awkward))]);
        break;
      }
      case 7: {  // blanks, tabs, '\r'
        const std::size_t at = pick(b.size() + 1);
        b.insert(at, bytes(1 + pick(40), " \t\r"[pick(3)]));
        break;
      }
      case 8:  // truncate
        b.resize(pick(b.size() + 1));
        break;
      case 10:
      case 11: {  // a number replaced by an awkward one of the same width (fixed columns survive)
        const auto ns = numbers(b);
        if (ns.empty()) break;
        const auto t = ns[pick(ns.size())];
        const std::size_t w = t.second - t.first;
        bytes v = awkward[pick(std::size(awkward))];
        if (v.size() > w) v.resize(w);
        b.replace(t.first, w, bytes(w - v.size(), ' ') + v);
        break;
      }
      case 9: {  // splice with another seed
        const bytes& o = seeds[pick(seeds.size())];
        const std::size_t cut = pick(b.size() + 1), from = pick(o.size() + 1);
        b = b.substr(0, cut) + o.substr(from);
        break;
      }
    }
  }
};

int usage() {
  std::fprintf(stderr,
               "usage: fuzz_<target> [--runs N] [--seed S] [--max-len BYTES] [--timeout-ms MS] "
               "[--save FILE] SEED_FILE_OR_DIR...\n       fuzz_<target> --replay FILE...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 10000, timeout_ms = 2000;
  std::uint64_t seed = 1;
  std::size_t max_len = 0;
  std::string save = "fuzz-crash-input";  // in the working directory
  bool replay = false;
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(usage());
      return argv[++i];
    };
    if (a == "--runs")
      runs = std::stol(value());
    else if (a == "--seed")
      seed = std::stoull(value());
    else if (a == "--max-len")
      max_len = std::stoul(value());
    else if (a == "--timeout-ms")
      timeout_ms = std::stol(value());
    else if (a == "--save")
      save = value();
    else if (a == "--replay")
      replay = true;
    else if (!a.empty() && a[0] == '-')
      return usage();
    else
      inputs.emplace_back(a);
  }
  std::vector<bytes> seeds;
  for (const auto& p : inputs) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());  // directory order is not reproducible
      for (const auto& f : files) seeds.push_back(read_file(f));
    } else if (std::filesystem::is_regular_file(p)) {
      seeds.push_back(read_file(p));
    } else {
      std::fprintf(stderr, "fuzz: no such seed file or directory: %s\n", p.string().c_str());
      return 2;
    }
  }
  if (seeds.empty()) return usage();
  save_path = save;
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, on_fatal_signal);
#if AZIMUTH_ASAN || AZIMUTH_UBSAN
  __sanitizer_set_death_callback([] { save_current(); });
#endif
  std::signal(SIGALRM, on_alarm);
  // a run that never returns is stopped by the alarm; one that returns late by the time check
  const unsigned alarm_s = static_cast<unsigned>(std::max(1L, (timeout_ms + 999) / 1000)) + 1;
  auto run_one = [&](const bytes& b) {
    current = &b;
    ::alarm(alarm_s);
    struct disarm {
      ~disarm() { ::alarm(0); }
    } d;
    const auto t0 = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  long counts[4] = {0, 0, 0, 0};
  double slowest = 0;
  if (replay) {
    for (const auto& s : seeds) run_one(s);
    std::printf("fuzz: replayed %zu inputs\n", seeds.size());
    return 0;
  }
  std::size_t longest = 0;
  for (const auto& s : seeds) longest = std::max(longest, s.size());
  if (max_len == 0) max_len = 2 * longest + 64;
  mutator m(seed);
  std::vector<std::size_t> good;  // seeds that gave a value
  const auto start = std::chrono::steady_clock::now();
  const long total = runs + static_cast<long>(seeds.size());
  for (long r = 0; r < total; ++r) {
    // the seeds themselves first, then the mutants
    const bytes input = r < static_cast<long>(seeds.size()) ? seeds[static_cast<std::size_t>(r)]
                                                            : m.mutate(seeds, good, max_len);
    const double ms = run_one(input);
    ++counts[static_cast<int>(azimuth_fuzz::last)];
    if (r < static_cast<long>(seeds.size()) && azimuth_fuzz::last == azimuth_fuzz::outcome::value)
      good.push_back(static_cast<std::size_t>(r));
    slowest = std::max(slowest, ms);
    if (ms > timeout_ms) {
      write_file(save, input);
      std::fprintf(stderr, "fuzz: input %ld took %.0f ms (> %ld ms): a hang; saved as %s\n", r, ms,
                   timeout_ms, save.c_str());
      return 1;
    }
  }
  current = nullptr;
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "fuzz: %ld inputs (%zu seeds + %ld mutants, seed %llu) in %.1f s: %ld values, %ld file "
      "errors, "
      "%ld parameter errors, %ld other project errors; slowest %.1f ms\n",
      total, seeds.size(), runs, static_cast<unsigned long long>(seed), secs, counts[0], counts[1],
      counts[2], counts[3], slowest);
  return 0;
}
