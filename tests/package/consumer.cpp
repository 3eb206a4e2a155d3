// Uses the umbrella header and a compiled part of the installed library.
#include <phm/phm.hpp>

#include <iostream>

int main(int argc, char** argv) {
  phm::io::Table table;
  table.add_column("x", phm::Vector::LinSpaced(3, 0.0, 1.0));
  const auto round_trip = phm::io::parse_csv(phm::io::format_csv(table));
  if (round_trip.column("x")[2] != 1.0) return 1;
  // A .mat file through the installed backend module (docs/io.md, "Backends"), found at run time.
  if (argc > 1) {
    phm::io::ReadOptions o;
    o.variables = {"_DE_time"};
    const phm::io::Table mat = phm::io::read_table(argv[1], o);
    std::cout << "mat " << mat.names().front() << ' ' << mat.rows() << '\n';
  }
  std::cout << "phm " << phm::version_string() << '\n';
  return 0;
}
