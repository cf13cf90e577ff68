// Benchmark of the kron-network/1 reader: each file read 5 times by ReadNetwork (simdjson)
// and by the reference parser alone (nlohmann's SAX), the median in MB/s; and the first
// read of the process by simdjson, as `kron simulate` reads (into memory the process has
// not touched before, which the kernel zeroes first).
//
//   build/bin/kron_bench_read FILE...     (for example a generated feeder, kron generate)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "network/network_json.h"

int main(int argc, char** argv) {
  std::printf("%-40s %10s %8s %14s %14s %14s\n", "file", "MB", "buses", "first MB/s", "simdjson MB/s",
              "nlohmann MB/s");
  for (int i = 1; i < argc; ++i) {
    const double mb = double(std::filesystem::file_size(argv[i])) / 1e6;
    double rate[2], first = 0;
    size_t buses = 0;
    for (int reference = 0; reference < 2; ++reference) {
      std::vector<double> s;
      for (int r = 0; r < 5; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const kron::Network net = kron::ReadNetworkJson(argv[i], reference);
        s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        if (i == 1 && reference == 0 && r == 0) first = mb / s.back();
        buses = net.buses.size();
      }
      std::sort(s.begin(), s.end());
      rate[reference] = mb / s[2];
    }
    std::printf("%-40s %10.1f %8zu %14s %14.0f %14.0f\n", argv[i], mb, buses,
                i == 1 ? std::to_string(int(first)).c_str() : "", rate[0], rate[1]);
  }
  return 0;
}
