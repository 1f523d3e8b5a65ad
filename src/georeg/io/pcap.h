#pragma once
// A minimal streaming reader of classic libpcap capture files that yields the
// IPv4 UDP datagrams in them: both byte orders, microsecond (0xa1b2c3d4) and
// nanosecond (0xa1b23c4d) magic, link type Ethernet (with 802.1Q / 802.1ad
// VLAN tags) and raw IPv4. IPv4 fragments are reassembled; datagrams whose
// fragments never all arrive are counted and skipped. Everything else
// (non-IPv4, non-UDP, captures cut short by the snap length) is counted and
// skipped. A record cut off by the end of the file, a bad file header or a
// malformed IPv4/UDP header is an InputError naming the byte offset.
// Hand-written rather than libpcap: the format is a 24-byte header and
// 16-byte record headers, and it avoids a package.
#include <cstdint>
#include <fstream>
#include <istream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace georeg::io {

/// One UDP datagram found in the capture.
struct PcapUdpDatagram {
  double t = 0.0;                  ///< capture time of the (last) record [s since 1970]
  std::uint32_t src_ip = 0, dst_ip = 0;  ///< IPv4 addresses (host order)
  std::uint16_t src_port = 0, dst_port = 0;
  std::uint64_t record_offset = 0;  ///< byte offset of the record header in the file (of the last fragment)
  std::vector<std::uint8_t> payload;  ///< UDP payload
};

/// What the reader saw and skipped.
struct PcapStats {
  std::uint64_t records = 0;              ///< pcap records read
  std::uint64_t udp_datagrams = 0;        ///< datagrams returned by next()
  std::uint64_t skipped_non_ipv4 = 0;     ///< other EtherTypes (ARP, IPv6, ...)
  std::uint64_t skipped_non_udp = 0;      ///< IPv4 with another protocol (TCP, ICMP, ...)
  std::uint64_t skipped_truncated = 0;    ///< records shorter than the packet (snap length)
  std::uint64_t fragments = 0;            ///< IPv4 fragments read
  std::uint64_t reassembled = 0;          ///< datagrams reassembled from fragments
  std::uint64_t incomplete_fragmented = 0;  ///< fragmented datagrams never completed (skipped)
};

class PcapReader {
 public:
  /// Opens the file and reads its global header (InputError if it is not a pcap file).
  explicit PcapReader(const std::string& path);
  /// Reads from a stream (not owned; must outlive the reader); `name` appears in errors.
  PcapReader(std::istream& in, const std::string& name);

  /// Next UDP datagram; false at the end of the file.
  bool next(PcapUdpDatagram& out);

  const PcapStats& stats() const { return stats_; }
  int link_type() const { return link_type_; }
  bool nanosecond() const { return nanosecond_; }
  const std::string& path() const { return path_; }
  /// Size of the file [bytes].
  std::uint64_t file_size() const { return file_size_; }

 private:
  struct Fragments {
    std::vector<std::uint8_t> data;     ///< IP payload, by fragment offset
    std::vector<std::pair<std::size_t, std::size_t>> pieces;  ///< [begin, end) received
    std::size_t total = 0;              ///< payload length, known once the last fragment arrived
    bool have_last = false;
  };
  using FragmentKey = std::tuple<std::uint32_t, std::uint32_t, std::uint16_t, std::uint8_t>;

  void read_file_header();
  bool read_exact(void* dst, std::size_t n);
  std::uint32_t u32(const unsigned char* p) const;
  std::uint16_t u16(const unsigned char* p) const;
  /// Parses one record's link-layer frame; true when `out` holds a datagram.
  bool parse_frame(const std::vector<std::uint8_t>& frame, std::uint64_t offset, PcapUdpDatagram& out);
  bool parse_udp(const std::uint8_t* ip_payload, std::size_t len, std::uint64_t offset, PcapUdpDatagram& out);

  std::string path_;
  std::ifstream file_;
  std::istream* in_ = nullptr;
  std::uint64_t file_size_ = 0;
  std::uint64_t offset_ = 0;
  bool swapped_ = false;
  bool nanosecond_ = false;
  int link_type_ = 1;
  std::uint32_t snaplen_ = 0;
  PcapStats stats_;
  std::map<FragmentKey, Fragments> fragments_;
  std::vector<std::uint8_t> frame_;
};

}  // namespace georeg::io
