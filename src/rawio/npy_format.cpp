#include "rawio/npy_format.h"

#include <cctype>
#include <cstring>

#include "cspz/grid.h"

namespace cspz::detail {

namespace {

constexpr uint8_t kNpyMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};

// The text after `'key':` in the header dict, whitespace skipped; npos when absent.
size_t value_of(const std::string& h, const char* key) {
  const std::string k1 = std::string("'") + key + "'", k2 = std::string("\"") + key + "\"";
  size_t at = h.find(k1);
  size_t len = k1.size();
  if (at == std::string::npos) at = h.find(k2);
  if (at == std::string::npos) return std::string::npos;
  at += len;
  while (at < h.size() && std::isspace(static_cast<unsigned char>(h[at]))) ++at;
  if (at >= h.size() || h[at] != ':') return std::string::npos;
  ++at;
  while (at < h.size() && std::isspace(static_cast<unsigned char>(h[at]))) ++at;
  return at;
}

Status bad(const std::string& name, const std::string& what) { return Status::invalid_argument(name + ": " + what); }

}  // namespace

Result<NpyArray> parse_npy(const RandomAccessFile& file) {
  const std::string& name = file.name();
  std::span<const uint8_t> all;
  CSPZ_RETURN_IF_ERROR(file.read(0, static_cast<size_t>(file.size()), &all, nullptr));
  if (all.size() < 10 || std::memcmp(all.data(), kNpyMagic, 6) != 0) return bad(name, "not an .npy file");
  const uint8_t major = all[6];
  size_t header_len = 0, header_at = 0;
  if (major == 1) {
    header_len = all[8] | (size_t{all[9]} << 8);
    header_at = 10;
  } else if (major == 2 || major == 3) {
    if (all.size() < 12) return bad(name, "truncated .npy header");
    header_len = all[8] | (size_t{all[9]} << 8) | (size_t{all[10]} << 16) | (size_t{all[11]} << 24);
    header_at = 12;
  } else {
    return bad(name, ".npy version " + std::to_string(major) + " is not supported");
  }
  if (header_len > all.size() - header_at) return bad(name, "truncated .npy header");
  const std::string h(reinterpret_cast<const char*>(all.data() + header_at), header_len);

  NpyArray out;
  size_t at = value_of(h, "descr");
  if (at == std::string::npos || (h[at] != '\'' && h[at] != '"')) return bad(name, ".npy header has no descr");
  const size_t end = h.find(h[at], at + 1);
  if (end == std::string::npos) return bad(name, ".npy header has a broken descr");
  out.descr = h.substr(at + 1, end - at - 1);

  at = value_of(h, "fortran_order");
  if (at == std::string::npos) return bad(name, ".npy header has no fortran_order");
  if (h.compare(at, 4, "True") == 0)
    return bad(name, "the array is in Fortran order; cspz takes C order (np.ascontiguousarray)");
  if (h.compare(at, 5, "False") != 0) return bad(name, ".npy header has a broken fortran_order");

  at = value_of(h, "shape");
  if (at == std::string::npos || h[at] != '(') return bad(name, ".npy header has no shape");
  const size_t close = h.find(')', at);
  if (close == std::string::npos) return bad(name, ".npy header has a broken shape");
  for (size_t i = at + 1; i < close;) {
    if (std::isdigit(static_cast<unsigned char>(h[i]))) {
      int64_t v = 0;
      for (; i < close && std::isdigit(static_cast<unsigned char>(h[i])); ++i) {
        if (v > (INT64_MAX - 9) / 10) return bad(name, ".npy shape is too large");
        v = v * 10 + (h[i] - '0');
      }
      out.shape.push_back(v);
    } else if (h[i] == ',' || std::isspace(static_cast<unsigned char>(h[i]))) {
      ++i;
    } else {
      return bad(name, ".npy header has a broken shape");
    }
  }
  if (out.shape.empty() || out.shape.size() > static_cast<size_t>(kMaxRank)) {
    return bad(name, "the array has rank " + std::to_string(out.shape.size()) + "; cspz takes 1.." +
                         std::to_string(kMaxRank) + " joints");
  }
  size_t item = 0;
  if (out.descr.size() >= 2 && std::isdigit(static_cast<unsigned char>(out.descr.back())))
    item = out.descr.back() - '0';
  uint64_t bytes = item;
  for (const int64_t n : out.shape) {
    if (n == 0) return bad(name, "the array is empty");
    if (bytes > UINT64_MAX / static_cast<uint64_t>(n)) return bad(name, ".npy shape is too large");
    bytes *= static_cast<uint64_t>(n);
  }
  const size_t data_at = header_at + header_len;
  if (bytes != all.size() - data_at) {
    return bad(name, "holds " + std::to_string(all.size() - data_at) + " data bytes, its header says " +
                         std::to_string(bytes));
  }
  out.data = all.subspan(data_at);
  return out;
}

std::vector<uint8_t> npy_header(const std::string& descr, const std::vector<int64_t>& shape) {
  std::string dims;
  for (size_t i = 0; i < shape.size(); ++i) dims += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) dims += ",";  // a Python 1-tuple
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  const bool v2 = dict.size() + 11 > 65535;
  const size_t prefix = v2 ? 12 : 10;
  size_t total = prefix + dict.size() + 1;  // + '\n'
  total = (total + 63) / 64 * 64;           // numpy aligns the data to 64 bytes
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  std::vector<uint8_t> out(kNpyMagic, kNpyMagic + 6);
  out.push_back(v2 ? 2 : 1);
  out.push_back(0);
  const size_t len = dict.size();
  out.push_back(static_cast<uint8_t>(len));
  out.push_back(static_cast<uint8_t>(len >> 8));
  if (v2) {
    out.push_back(static_cast<uint8_t>(len >> 16));
    out.push_back(static_cast<uint8_t>(len >> 24));
  }
  out.insert(out.end(), dict.begin(), dict.end());
  return out;
}

}  // namespace cspz::detail
