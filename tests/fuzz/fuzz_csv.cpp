// Fuzzes the CSV reader: any bytes must give rows or an Error, never a crash or a hang.
#include <cstdint>
#include <string>

#include "spinstrike/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto reader = spinstrike::CsvReader::FromString("fuzz.csv", text, {"frame", "t_ms"});
  if (!reader) return 0;
  for (int rows = 0; rows < 100000; ++rows) {
    auto more = reader->Next();
    if (!more || !*more) break;
    for (size_t c = 0; c < reader->header().size(); ++c) {
      (void)reader->Number(static_cast<int>(c));
      (void)reader->FiniteNumber(static_cast<int>(c));
    }
  }
  return 0;
}
