#include "planners/team.hpp"

#include <cstdint>
#include <stdexcept>

namespace decant::planning {

void Team::send_to_root(int, const std::string&) { throw std::logic_error("a team of one has no root to send to"); }

std::optional<std::pair<int, std::string>> Team::receive(bool) {
  throw std::logic_error("a team of one receives nothing");
}

Team& solo_team() {
  static Team solo;
  return solo;
}

namespace {

// Strings as one blob: each as its length (8 bytes, little end first), then its bytes.
std::string pack(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) {
    for (int k = 0; k < 8; ++k)
      out.push_back(static_cast<char>((static_cast<std::uint64_t>(p.size()) >> (8 * k)) & 0xFF));
    out += p;
  }
  return out;
}

std::vector<std::string> unpack(const std::string& blob, std::size_t count) {
  std::vector<std::string> parts;
  std::size_t at = 0;
  while (parts.size() < count) {
    if (at + 8 > blob.size()) throw std::runtime_error("team: a broadcast arrived truncated");
    std::uint64_t size = 0;
    for (int k = 0; k < 8; ++k) size |= static_cast<std::uint64_t>(static_cast<unsigned char>(blob[at + k])) << (8 * k);
    at += 8;
    if (at + size > blob.size()) throw std::runtime_error("team: a broadcast arrived truncated");
    parts.push_back(blob.substr(at, size));
    at += size;
  }
  return parts;
}

}  // namespace

std::vector<std::string> share_jobs(Team& team, int count, const std::function<std::string(int)>& work,
                                    const std::function<void(int, const std::string&)>& finished) {
  const int members = team.size(), me = team.rank();
  if (members == 1) {
    std::vector<std::string> results;
    for (int j = 0; j < count; ++j) {
      results.push_back(work(j));
      if (finished) finished(j, results.back());
    }
    return results;
  }
  std::vector<std::string> results(static_cast<std::size_t>(count));
  if (!team.is_root()) {
    for (int j = me; j < count; j += members) team.send_to_root(j, work(j));
    team.finish_sends();
    return unpack(team.broadcast(""), static_cast<std::size_t>(count));
  }
  std::vector<bool> have(static_cast<std::size_t>(count), false);
  int received = 0;
  auto take = [&](int job, std::string bytes) {
    if (job < 0 || job >= count || have[job]) throw std::runtime_error("team: an unexpected result arrived");
    have[job] = true;
    results[job] = std::move(bytes);
    ++received;
    if (finished) finished(job, results[job]);
  };
  for (int j = 0; j < count; j += members) {
    take(j, work(j));
    while (auto next = team.receive(false)) take(next->first, std::move(next->second));
  }
  while (received < count) {
    auto next = team.receive(true);
    take(next->first, std::move(next->second));
  }
  return unpack(team.broadcast(pack(results)), static_cast<std::size_t>(count));
}

}  // namespace decant::planning
