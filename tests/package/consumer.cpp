// Uses the umbrella header and a compiled part of the installed library.
#include <phm/phm.hpp>

#include <iostream>

int main() {
  phm::io::Table table;
  table.add_column("x", phm::Vector::LinSpaced(3, 0.0, 1.0));
  const auto round_trip = phm::io::parse_csv(phm::io::format_csv(table));
  if (round_trip.column("x")[2] != 1.0) return 1;
  std::cout << "phm " << phm::version_string() << '\n';
  return 0;
}
