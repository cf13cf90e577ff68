// Fuzz harness: the network reader for .json files (ReadAnyNetwork), with the checks every
// network gets (CheckNetwork); and the same bytes read with the reference parser alone
// (nlohmann's SAX), which must give the same network or the same refusal, word for word:
// simdjson is only the fast path (a difference is a finding: abort).
#include <cstdlib>

#include "fuzz_input.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"
#include "network/network_json.h"

namespace {

// What a read gave: the refusal, or the network's every field.
std::string Outcome(const std::string& path, bool reference) {
  try {
    const kron::Network n = kron::ReadNetworkJson(path, reference);
    std::string s = n.name + '|' + std::to_string(n.base_mva) + '|' + std::to_string(n.base_kv) +
                    '|' + std::to_string(n.frequency_hz);
    auto num = [&](double v) {
      s.append(reinterpret_cast<const char*>(&v), sizeof v);  // bit for bit
    };
    for (const kron::Bus& b : n.buses) {
      s += '|' + b.id + '|' + std::to_string(b.load_shape);
      for (double v : {b.p_load, b.q_load, b.rating}) num(v);
      for (const auto& [k, v] : b.extra) s += k, num(v);
    }
    for (const kron::Line& l : n.lines) {
      s += '|' + std::to_string(l.from) + '-' + std::to_string(l.to);
      num(l.r), num(l.x);
      for (const auto& [k, v] : l.extra) s += k, num(v);
    }
    for (const kron::LoadShape& sh : n.load_shapes) {
      s += '|' + sh.name;
      num(sh.period);
      for (double v : sh.t) num(v);
      for (double v : sh.mult) num(v);
    }
    return "ok:" + s;
  } catch (const kron::Error& e) {
    return std::string("refused:") + e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = kron::fuzz::WriteParts(data, size, "net", ".json");
  try {
    kron::ImportReport report;
    kron::Network net = kron::ReadAnyNetwork(path, &report);
    kron::CheckNetwork(net);
  } catch (const kron::Error&) {
  }
  if (Outcome(path, false) != Outcome(path, true)) std::abort();
  return 0;
}
