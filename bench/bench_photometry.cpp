// Photometry readers over the real corpus (../shared/photometry/real): bytes per second.
#include <benchmark/benchmark.h>

#include <luxgrid/luxgrid.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

struct Corpus {
  std::vector<std::pair<std::string, std::string>> ies, ldt;  // name, bytes
};

const Corpus& corpus() {
  static const Corpus c = [] {
    Corpus out;
    const std::filesystem::path dir = LUXGRID_REAL_PHOTOMETRY_DIR;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return out;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      std::ifstream in(e.path(), std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      // Keep only the files that parse (the broken ones are tested elsewhere).
      try {
        if (ext == ".ies") {
          luxgrid::parse_ies(bytes, e.path().filename().string(), dir.string());
          out.ies.emplace_back(e.path().filename().string(), bytes);
        } else if (ext == ".ldt") {
          luxgrid::parse_ldt(bytes, e.path().filename().string());
          out.ldt.emplace_back(e.path().filename().string(), bytes);
        }
      } catch (const luxgrid::Error&) {
      }
    }
    return out;
  }();
  return c;
}

template <bool Ies>
void BM_ReadCorpus(benchmark::State& state) {
  const auto& files = Ies ? corpus().ies : corpus().ldt;
  if (files.empty()) {
    state.SkipWithError("real photometry corpus not found (LUXGRID_REAL_PHOTOMETRY_DIR)");
    return;
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (const auto& [name, text] : files) {
      auto p = Ies ? luxgrid::parse_ies(text, name, LUXGRID_REAL_PHOTOMETRY_DIR) : luxgrid::parse_ldt(text, name);
      benchmark::DoNotOptimize(p.candela.data());
      bytes += text.size();
    }
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["files"] = static_cast<double>(files.size());
}
BENCHMARK(BM_ReadCorpus<true>)->Name("BM_ReadIesCorpus")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadCorpus<false>)->Name("BM_ReadLdtCorpus")->Unit(benchmark::kMillisecond);

}  // namespace
