// Fuzzes the dataset and throw-points readers.
#include "fuzz_file.hpp"
#include "spinstrike/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = FuzzFile(data, size, ".csv");
  (void)spinstrike::ReadDataset(path);
  (void)spinstrike::ReadThrowPoints(path);
  return 0;
}
