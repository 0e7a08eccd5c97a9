// Rattler removal by repeated pruning (backbone_coordination.hpp): a queue of pellets below the
// contact threshold; each removal lowers its backbone neighbours' counts. O(contacts).
#include "dem/observers/backbone_coordination.hpp"

#include <stdexcept>

namespace fz::dem {

BackboneCoordination backbone_coordination(std::size_t n, const ContactRecord& record,
                                           int min_contacts) {
  if (min_contacts < 0) throw std::invalid_argument("backbone_coordination: min_contacts < 0");
  BackboneCoordination b;
  b.in_backbone.assign(n, 1);
  std::vector<int> count(n, 0);
  // Pellet-pellet adjacency in compressed rows.
  std::vector<std::size_t> start(n + 1, 0);
  for (const auto& c : record.pairs)
    if (c.normal > 0) {
      if (c.i >= n || c.j >= n) throw std::invalid_argument("backbone_coordination: index");
      ++start[c.i + 1], ++start[c.j + 1];
    }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> adj(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const auto& c : record.pairs)
    if (c.normal > 0) {
      adj[fill[c.i]++] = c.j, adj[fill[c.j]++] = c.i;
      ++count[c.i], ++count[c.j];
    }
  for (const auto& w : record.walls)
    if (w.normal > 0) {
      if (w.i >= n) throw std::invalid_argument("backbone_coordination: index");
      ++count[w.i];
    }
  std::vector<std::uint32_t> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (count[i] < min_contacts) queue.push_back(static_cast<std::uint32_t>(i)), b.in_backbone[i] = 0;
  while (!queue.empty()) {
    const std::uint32_t r = queue.back();
    queue.pop_back();
    for (std::size_t k = start[r]; k < start[r + 1]; ++k) {
      const std::uint32_t j = adj[k];
      if (!b.in_backbone[j]) continue;
      if (--count[j] < min_contacts) b.in_backbone[j] = 0, queue.push_back(j);
    }
  }
  b.contacts.assign(n, 0);
  std::size_t kept = 0;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!b.in_backbone[i]) {
      ++b.rattlers;
      continue;
    }
    b.contacts[i] = static_cast<std::uint16_t>(count[i]);
    sum += count[i];
    ++kept;
  }
  b.mean = kept ? sum / static_cast<double>(kept) : 0.0;
  return b;
}

}  // namespace fz::dem
