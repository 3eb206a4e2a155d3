// Runs the Modelica Standard Library Rotational examples built from phm components
// (src/dynamics/msl_examples.cpp) and writes each one's plotted signals as CSV.
//   msl_examples [out_dir] [name ...]      (default: every example into the current directory)
#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace msl = phm::dynamics::rotational::msl;

int main(int argc, char** argv) {
  try {
    const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
    const std::vector<std::string> wanted(argv + std::min(argc, 2), argv + argc);
    std::filesystem::create_directories(dir);
    for (const msl::Example& e : msl::all_examples()) {
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), e.name) == wanted.end()) continue;
      const auto result = phm::dynamics::rotational::simulate(e.model, e.options);
      phm::io::Table table;
      table.add_column("t", result.t);
      for (const auto& s : e.signals) table.add_column(s, result.column(s));
      phm::io::write_csv(dir / (e.name + ".csv"), table);
      std::cout << e.name << ": " << phm::dynamics::to_string(result.status) << ", " << result.steps << " steps, "
                << result.events.size() << " friction events -> " << (dir / (e.name + ".csv")).string() << '\n';
    }
  } catch (const std::exception& ex) {
    std::cerr << "msl_examples: error: " << ex.what() << '\n';
    return 1;
  }
}
