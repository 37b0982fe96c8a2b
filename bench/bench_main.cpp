// Entry point of regolith_bench.
//   regolith_bench [Google Benchmark flags]        runs the benchmarks (docs/performance.md)
//   regolith_bench --work-precision=FILE.csv       writes the work-precision table and exits
//   regolith_bench --inversion-accuracy=FILE.csv   writes the inversion accuracy-time table, exits
//   regolith_bench --method-failures=FILE.md       writes the where-methods-break table, exits

#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <string>

namespace regolith_bench {
int write_work_precision(const std::string& path);   // work_precision.cpp
int write_inversion_accuracy(const std::string& path);   // inversion_accuracy.cpp
int write_method_failures(const std::string& path);      // method_failures.cpp
}

namespace {
// "model name" of /proc/cpuinfo with family / model / stepping (a virtual machine may report
// only the vendor's family name).
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name, family, model, stepping;
  auto value = [](const std::string& l) {
    const auto p = l.find(':');
    return p == std::string::npos ? std::string() : l.substr(l.find_first_not_of(" \t", p + 1));
  };
  while (std::getline(in, line)) {
    if (name.empty() && line.rfind("model name", 0) == 0) name = value(line);
    else if (family.empty() && line.rfind("cpu family", 0) == 0) family = value(line);
    else if (model.empty() && line.rfind("model\t", 0) == 0) model = value(line);
    else if (stepping.empty() && line.rfind("stepping", 0) == 0) stepping = value(line);
  }
  return name + " (family " + family + ", model " + model + ", stepping " + stepping + ")";
}
}  // namespace

int main(int argc, char** argv) {
  const char* flag = "--work-precision=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], flag, std::strlen(flag)) == 0)
      return regolith_bench::write_work_precision(argv[i] + std::strlen(flag));
  const char* accuracy = "--inversion-accuracy=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], accuracy, std::strlen(accuracy)) == 0)
      return regolith_bench::write_inversion_accuracy(argv[i] + std::strlen(accuracy));
  const char* failures = "--method-failures=";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], failures, std::strlen(failures)) == 0)
      return regolith_bench::write_method_failures(argv[i] + std::strlen(failures));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("cpu_model", cpu_model());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
