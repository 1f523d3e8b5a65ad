#include "georeg/io/pcap.h"

#include <algorithm>
#include <cstring>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

constexpr std::uint32_t kPcapMagicUs = 0xa1b2c3d4;
constexpr std::uint32_t kPcapMagicNs = 0xa1b23c4d;
constexpr int kLinkEthernet = 1;
constexpr int kLinkRaw = 101;   // LINKTYPE_RAW: the record starts with the IP header
constexpr int kLinkIpv4 = 228;  // LINKTYPE_IPV4
constexpr std::size_t kPcapFileHeader = 24;
constexpr std::size_t kPcapRecordHeader = 16;
constexpr std::size_t kEthernetHeader = 14;
constexpr std::uint16_t kEtherIpv4 = 0x0800;
constexpr std::uint16_t kEtherVlan = 0x8100;
constexpr std::uint16_t kEtherQinQ = 0x88a8;
constexpr std::uint8_t kIpProtoUdp = 17;
constexpr std::size_t kUdpHeader = 8;
constexpr std::uint32_t kMaxRecord = 1u << 24;  // larger records are a corrupt length

std::uint16_t pcap_be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t pcap_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

}  // namespace

PcapReader::PcapReader(const std::string& path) : path_(path), file_(path, std::ios::binary), in_(&file_) {
  if (!file_) throw InputError(path, "", "cannot open the file for reading");
  read_file_header();
}

PcapReader::PcapReader(std::istream& in, const std::string& name) : path_(name), in_(&in) { read_file_header(); }

void PcapReader::read_file_header() {
  const std::string& path = path_;
  const auto start = in_->tellg();
  in_->seekg(0, std::ios::end);
  file_size_ = static_cast<std::uint64_t>(in_->tellg() - start);
  in_->seekg(start);
  unsigned char h[kPcapFileHeader];
  if (!read_exact(h, sizeof h))
    throw InputError(path, InputError::byte(0), "expected a 24-byte pcap file header, file has " +
                                                    std::to_string(file_size_) + " bytes");
  std::uint32_t magic = 0;
  std::memcpy(&magic, h, 4);
  const std::uint32_t swapped = __builtin_bswap32(magic);
  if (magic == kPcapMagicUs || magic == kPcapMagicNs) {
    swapped_ = false;
  } else if (swapped == kPcapMagicUs || swapped == kPcapMagicNs) {
    swapped_ = true;
    magic = swapped;
  } else {
    throw InputError(path, InputError::byte(0),
                     "expected the pcap magic a1b2c3d4 or a1b23c4d (either byte order; pcapng is not supported)");
  }
  nanosecond_ = magic == kPcapMagicNs;
  const std::uint16_t major = u16(h + 4);
  if (major != 2) throw InputError(path, InputError::byte(4), "expected pcap format version 2.x, got " + std::to_string(major));
  snaplen_ = u32(h + 16);
  link_type_ = static_cast<int>(u32(h + 20) & 0xffff);
  if (link_type_ != kLinkEthernet && link_type_ != kLinkRaw && link_type_ != kLinkIpv4)
    throw InputError(path, InputError::byte(20),
                     "expected link type 1 (Ethernet), 101 or 228 (raw IPv4), got " + std::to_string(link_type_));
}

bool PcapReader::read_exact(void* dst, std::size_t n) {
  in_->read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  const auto got = static_cast<std::size_t>(in_->gcount());
  offset_ += got;
  return got == n;
}

std::uint32_t PcapReader::u32(const unsigned char* p) const {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);
  return swapped_ ? __builtin_bswap32(v) : v;
}
std::uint16_t PcapReader::u16(const unsigned char* p) const {
  std::uint16_t v = 0;
  std::memcpy(&v, p, 2);
  return swapped_ ? __builtin_bswap16(v) : v;
}

bool PcapReader::next(PcapUdpDatagram& out) {
  for (;;) {
    const std::uint64_t rec = offset_;
    unsigned char h[kPcapRecordHeader];
    in_->read(reinterpret_cast<char*>(h), sizeof h);
    const auto got = static_cast<std::size_t>(in_->gcount());
    offset_ += got;
    if (got == 0) {
      stats_.incomplete_fragmented += fragments_.size();
      fragments_.clear();
      return false;
    }
    if (got != sizeof h)
      throw InputError(path_, InputError::byte(rec), "truncated record header: expected 16 bytes, file ends after " +
                                                         std::to_string(got));
    const std::uint32_t sec = u32(h), frac = u32(h + 4), incl = u32(h + 8), orig = u32(h + 12);
    if (incl > kMaxRecord || (snaplen_ > 0 && incl > std::max<std::uint32_t>(snaplen_, 1u << 16)))
      throw InputError(path_, InputError::byte(rec + 8),
                       "record length " + std::to_string(incl) + " exceeds the snap length " + std::to_string(snaplen_));
    bool complete = incl <= file_size_ - offset_;  // checked before allocating a corrupt length
    if (complete) {
      frame_.resize(incl);
      complete = read_exact(frame_.data(), incl);
    }
    if (!complete)
      throw InputError(path_, InputError::byte(rec),
                       "truncated record: expected " + std::to_string(incl) + " bytes after the record header, file has " +
                           std::to_string(file_size_ - rec - kPcapRecordHeader));
    ++stats_.records;
    if (incl < orig) {
      ++stats_.skipped_truncated;
      continue;
    }
    out.t = static_cast<double>(sec) + static_cast<double>(frac) * (nanosecond_ ? 1e-9 : 1e-6);
    out.record_offset = rec;
    if (parse_frame(frame_, rec, out)) {
      ++stats_.udp_datagrams;
      return true;
    }
  }
}

bool PcapReader::parse_frame(const std::vector<std::uint8_t>& frame, std::uint64_t offset, PcapUdpDatagram& out) {
  const std::uint64_t data_offset = offset + kPcapRecordHeader;
  std::size_t pos = 0;
  if (link_type_ == kLinkEthernet) {
    if (frame.size() < kEthernetHeader)
      throw InputError(path_, InputError::byte(data_offset), "expected a 14-byte Ethernet header");
    std::uint16_t ether = pcap_be16(frame.data() + 12);
    pos = kEthernetHeader;
    while (ether == kEtherVlan || ether == kEtherQinQ) {  // 802.1Q / 802.1ad tag: TCI, then the inner EtherType
      if (frame.size() < pos + 4)
        throw InputError(path_, InputError::byte(data_offset + pos), "expected a 4-byte 802.1Q VLAN tag");
      ether = pcap_be16(frame.data() + pos + 2);
      pos += 4;
    }
    if (ether != kEtherIpv4) {
      ++stats_.skipped_non_ipv4;
      return false;
    }
  }
  const std::uint8_t* ip = frame.data() + pos;
  const std::size_t avail = frame.size() - pos;
  const std::uint64_t ip_offset = data_offset + pos;
  if (avail < 20 || (ip[0] >> 4) != 4) {
    if (link_type_ != kLinkEthernet && avail >= 1 && (ip[0] >> 4) != 4) {
      ++stats_.skipped_non_ipv4;
      return false;
    }
    throw InputError(path_, InputError::byte(ip_offset), "expected an IPv4 header (version 4, at least 20 bytes)");
  }
  const std::size_t ihl = std::size_t{ip[0] & 0x0fu} * 4;
  const std::size_t total = pcap_be16(ip + 2);
  if (ihl < 20 || total < ihl || total > avail)
    throw InputError(path_, InputError::byte(ip_offset),
                     "bad IPv4 header: header length " + std::to_string(ihl) + ", total length " + std::to_string(total) +
                         ", " + std::to_string(avail) + " bytes captured");
  const std::uint8_t proto = ip[9];
  if (proto != kIpProtoUdp) {
    ++stats_.skipped_non_udp;
    return false;
  }
  out.src_ip = pcap_be32(ip + 12);
  out.dst_ip = pcap_be32(ip + 16);
  const std::uint16_t flags_frag = pcap_be16(ip + 6);
  const bool more = (flags_frag & 0x2000) != 0;
  const std::size_t frag_off = std::size_t{flags_frag & 0x1fffu} * 8;
  const std::uint8_t* payload = ip + ihl;
  const std::size_t len = total - ihl;
  if (!more && frag_off == 0) return parse_udp(payload, len, ip_offset + ihl, out);

  // A fragment: collect by (source, destination, identification, protocol).
  ++stats_.fragments;
  const FragmentKey key{out.src_ip, out.dst_ip, pcap_be16(ip + 4), proto};
  Fragments& f = fragments_[key];
  if (f.data.size() < frag_off + len) f.data.resize(frag_off + len);
  std::copy(payload, payload + len, f.data.begin() + static_cast<std::ptrdiff_t>(frag_off));
  f.pieces.emplace_back(frag_off, frag_off + len);
  if (!more) {
    f.have_last = true;
    f.total = frag_off + len;
  }
  if (!f.have_last) return false;
  std::sort(f.pieces.begin(), f.pieces.end());
  std::size_t covered = 0;
  for (const auto& [b, e] : f.pieces) {
    if (b > covered) return false;  // a hole: wait for more fragments
    covered = std::max(covered, e);
  }
  if (covered < f.total) return false;
  std::vector<std::uint8_t> whole(f.data.begin(), f.data.begin() + static_cast<std::ptrdiff_t>(f.total));
  fragments_.erase(key);
  ++stats_.reassembled;
  return parse_udp(whole.data(), whole.size(), ip_offset + ihl, out);
}

bool PcapReader::parse_udp(const std::uint8_t* p, std::size_t len, std::uint64_t offset, PcapUdpDatagram& out) {
  if (len < kUdpHeader) throw InputError(path_, InputError::byte(offset), "expected an 8-byte UDP header");
  const std::size_t udp_len = pcap_be16(p + 4);
  if (udp_len < kUdpHeader || udp_len > len)
    throw InputError(path_, InputError::byte(offset + 4),
                     "UDP length " + std::to_string(udp_len) + " does not fit the " + std::to_string(len) +
                         "-byte IPv4 payload");
  out.src_port = pcap_be16(p);
  out.dst_port = pcap_be16(p + 2);
  out.payload.assign(p + kUdpHeader, p + udp_len);
  return true;
}

}  // namespace georeg::io
