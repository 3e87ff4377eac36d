// recorder_decode: flight-recorder image -> CSV.
//   recorder_decode run.ttfr -o run.csv      (stdout without -o)
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <iterator>

#include "recorder_decode/recorder_decode.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Decode a firmware flight-recorder image (TTFR) to CSV"};
  std::string in_path;
  std::string out_path;
  app.add_option("input", in_path, "recorder image (App::recorder().export_to())")->required();
  app.add_option("-o,--output", out_path, "CSV file (default: stdout)");
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(in_path, std::ios::binary);
  if (!in) {
    std::cerr << "cannot open " << in_path << "\n";
    return 2;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  tt::tools::DecodedLog log;
  std::string err;
  if (!tt::tools::decode_recorder(bytes, log, err)) {
    std::cerr << in_path << ": " << err << "\n";
    return 1;
  }
  if (out_path.empty()) {
    tt::tools::write_recorder_csv(log, std::cout);
  } else {
    std::ofstream os(out_path);
    tt::tools::write_recorder_csv(log, os);
  }
  std::cerr << log.records.size() << " records (version " << log.version << ", " << log.dropped << " dropped)\n";
  return 0;
}
