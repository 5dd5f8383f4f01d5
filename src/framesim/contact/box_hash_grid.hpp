#pragma once
/// A uniform hash grid over axis-aligned boxes: the broad phase of body–body contact.
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace framesim::contact {

/// Boxes listed in every cubic cell of side h they overlap, cells hashed by their integer coordinates; a query
/// visits the cells its own box overlaps and keeps the stored boxes that intersect it. With h about the boxes'
/// typical size each box lands in a few cells, so building is O(#boxes) and a query O(1 + its answers) for
/// boxes of similar size (Teschner et al. 2003, "Optimized spatial hashing for collision detection").
class BoxHashGrid {
public:
  BoxHashGrid() = default;
  /// `boxes`: #boxes non-empty, finite boxes (metres). The cell side is h = max(`min_cell_size`, mean over the
  /// boxes of their largest extent), doubled while the boxes would fill more than 16·#boxes + 64 cell entries
  /// (a few huge boxes), so memory stays linear. `min_cell_size` > 0, metres.
  BoxHashGrid(std::vector<Eigen::AlignedBox3d> boxes, double min_cell_size);

  /// Appends to `out` the index of every stored box that intersects `box` (closed boxes), each once, in increasing
  /// order. `box` non-empty and finite. A query box spanning more cells than the grid has occupied falls back to a
  /// scan of all boxes.
  void query(const Eigen::AlignedBox3d& box, std::vector<std::int32_t>& out) const;

  [[nodiscard]] std::size_t size() const { return m_boxes.size(); }
  [[nodiscard]] double cell_size() const { return m_cell_size; }
  [[nodiscard]] const Eigen::AlignedBox3d& box(std::size_t i) const { return m_boxes[i]; }

private:
  struct CellKey {
    std::int64_t i = 0, j = 0, k = 0;
    bool operator==(const CellKey&) const = default;
    auto operator<=>(const CellKey&) const = default;
  };
  struct CellHash {
    std::size_t operator()(const CellKey& key) const;
  };
  /// The integer cell coordinates of x (clamped far outside any scene, so the conversion cannot overflow).
  [[nodiscard]] CellKey cell(const Eigen::Vector3d& x) const;

  std::vector<Eigen::AlignedBox3d> m_boxes;
  Eigen::Vector3d m_origin = Eigen::Vector3d::Zero(); ///< lowest corner of all boxes, metres
  double m_cell_size = 1.0;                           ///< h, metres
  std::vector<std::int32_t> m_entries;                ///< box indices grouped by cell, increasing within a cell
  std::unordered_map<CellKey, std::pair<std::uint32_t, std::uint32_t>, CellHash> m_cells; ///< [begin, end)
};

} // namespace framesim::contact
