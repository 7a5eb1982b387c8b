// CTest's fixture `tour`: makes the shared tour recording and map
// (support/tour_run.hpp) in the folder given, once per ctest run.
#include <iostream>

#include "support/tour_run.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: prepare_tour FOLDER\n";
    return 2;
  }
  if (const std::string failed = munes::test::prepare_tour(argv[1]); !failed.empty()) {
    std::cerr << "prepare_tour: " << failed << "\n";
    return 1;
  }
  return 0;
}
