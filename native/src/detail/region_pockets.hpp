#pragma once
// Pockets of A∪B, and the roots that keep frames from enclosing them.
//
// A pocket is a hole of A∪B that neither A nor B has: its rim runs along absorbed parts and
// along grown ones. A frame encloses it (a speck that neither input has) while the grown parts
// cover their stretch of its rim and the absorbed parts still cover theirs. A grown part shows a
// point of its rim once it shows the share of its area below that point's level, and an
// absorbed part until it keeps less than that share: so the frames enclose the pocket when the
// largest such shares on the two sides sum to at most 1. A part rooted away from the pocket has
// large shares on its rim, and the frames then open one side before the other closes.
//
// The shares are estimated before the solve, from the distances that grading computes (the
// field's rough shape), so that choosing costs no solve. The estimate can err either way: a
// pair may be rerooted for a pocket its frames would not have enclosed.
#include "coremorph/growth_options.hpp"
#include "detail/region_parts.hpp"

namespace coremorph::detail {

class PocketRoots {
 public:
  /// Finds the pockets of m's A∪B; P is not graded yet.
  PocketRoots(const RegionMesh& m, const RegionParts& P, HarmonicTiming timing);

  /// Grades part p from its longest core contact (grade_outer_values), noting for a part on a
  /// pocket's rim the shares it shows there. Parts may be graded on different threads at once.
  void grade(const RegionMesh& m, RegionParts& P, int p);

  /// Once every part is graded: per pocket that the frames would enclose, in the mesh's order,
  /// roots the parts on its rim at other long contacts if that opens it (the fewest changes,
  /// then the widest margin) and encloses no pocket that was open. Returns the parts rerooted
  /// (ascending), whose fields are to be solved again.
  std::vector<int> open(RegionParts& P);

 private:
  struct Rims {
    std::vector<std::vector<int>> parts;                  // per pocket
    std::vector<std::vector<std::vector<int>>> vertices;  // per pocket, per part on it: local vertices
  };
  // A part on some pocket's rim: its boundary, the roots it may take (its longest contact
  // first), and per root its grades and the shares it shows on each of its pockets' rims.
  struct Choice {
    PartBoundary boundary;
    std::vector<std::pair<int, int>> pockets;  // (pocket, its entry for this part)
    std::vector<int> runs;
    std::vector<std::vector<double>> grades, shares;
    bool all_roots = false;  // runs holds every root it may take, not the longest only
  };

  void add_root(const RegionParts& P, int p, int run);
  double rim_sum(const RegionParts& P, int q) const;

  HarmonicTiming timing_;
  Rims rims_;
  std::vector<Choice> choice_;  // per part
  std::vector<int> pick_;       // per part: its root, as an index into its runs
};

}  // namespace coremorph::detail
