#include "graspq/hull/convex_hull.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacet.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullHyperplane.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertex.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <sstream>
#include <streambuf>
#include <string_view>

namespace graspq {

namespace {

/// qhull's message stream when a limit is set. qhull reports its progress (option TFn) each time
/// it has created about n more facets, just before it adds the next point; at each report the
/// limits are checked and, past one, qhull is asked to stop before that point (qh.STOPpoint,
/// as option TV-n does), which it does without error and without post-merging. Progress reports
/// are not kept in the message text.
class LimitedMessages final : public std::streambuf {
 public:
  explicit LimitedMessages(const ConvexHullOptions& options) : options_(options) {}
  void attach(orgQhull::QhullQh* qh) { qh_ = qh; }
  const std::string& text() const { return text_; }
  ConvexHullStatus stopped() const { return stopped_; }
  std::size_t facetsCreated() const { return facets_created_; }

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    write(std::string_view(s, static_cast<std::size_t>(n)));
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      const char ch = traits_type::to_char_type(c);
      write(std::string_view(&ch, 1));
    }
    return traits_type::not_eof(c);
  }

 private:
  void write(std::string_view s) {
    // qhull's progress reports (messages 8118, 8119 and 8115), whole in one write each
    constexpr std::string_view kNext = "Next is point p";
    const bool report = s.find("qhull has created") != std::string_view::npos;
    if (!report && s.find("Testing all coplanar points") == std::string_view::npos) {
      if (text_.size() < (std::size_t{1} << 16)) text_.append(s);
      return;
    }
    if (qh_ == nullptr || stopped_ != ConvexHullStatus::kOk || !report) return;
    facets_created_ = static_cast<std::size_t>(qh_->facet_id);
    if (options_.max_facets != 0 && facets_created_ > options_.max_facets) {
      stopped_ = ConvexHullStatus::kFacetLimit;
    } else if (options_.deadline != std::chrono::steady_clock::time_point::max() &&
               std::chrono::steady_clock::now() > options_.deadline) {
      stopped_ = ConvexHullStatus::kTimeLimit;
    } else {
      return;
    }
    // "... Next is point p<id>(v<id>) ...": the point qhull adds next; stop before it.
    const std::size_t at = s.find(kNext);
    int point = -1;
    if (at != std::string_view::npos) {
      const std::string_view digits = s.substr(at + kNext.size());
      std::from_chars(digits.data(), digits.data() + digits.size(), point);
    }
    if (point >= 0) {
      qh_->STOPpoint = -point - 1;
    } else {
      stopped_ = ConvexHullStatus::kOk;  // unknown format: no way to stop, let it finish
    }
  }

  const ConvexHullOptions& options_;
  orgQhull::QhullQh* qh_ = nullptr;
  std::string text_;
  ConvexHullStatus stopped_ = ConvexHullStatus::kOk;
  std::size_t facets_created_ = 0;
};

/// The first `count` non-empty lines of qhull's report, joined with "; ".
std::string firstLines(const std::string& text, int count) {
  std::istringstream in(text);
  std::string line, out;
  while (count > 0 && std::getline(in, line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    out += (out.empty() ? "" : "; ") + line.substr(line.find_first_not_of(" \t"));
    --count;
  }
  return out;
}
}  // namespace

int numericalRank(const Eigen::Ref<const WrenchPoints>& points, double relative_tolerance) {
  if (points.rows() == 0) return 0;
  // Affine rank: the spread of the points about their mean (a set on a hyperplane that misses the
  // origin has full linear rank but is flat).
  const Eigen::MatrixXd centred = points.rowwise() - points.colwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (sigma(0) == 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) > relative_tolerance * sigma(0)) ++rank;
  }
  return rank;
}

ConvexHull convexHull6(const Eigen::Ref<const WrenchPoints>& points, const ConvexHullOptions& options) {
  ConvexHull hull;
  hull.options = options.qhull_options;
  hull.rank = numericalRank(points, options.rank_tolerance);
  if (hull.rank < 6) {  // also every set of fewer than 7 points
    hull.status = ConvexHullStatus::kRankDeficient;
    hull.message = "points span " + std::to_string(hull.rank) + " of 6 dimensions";
    return hull;
  }
  // qhull reads the coordinates in place; a contiguous row-major copy is made only if needed.
  const WrenchPoints contiguous = points;
  const bool limited = options.max_facets != 0 || options.deadline != std::chrono::steady_clock::time_point::max();
  LimitedMessages limited_messages(options);
  std::ostream limited_stream(&limited_messages);
  std::ostringstream plain_messages;
  std::ostream& qhull_stream = limited ? limited_stream : static_cast<std::ostream&>(plain_messages);
  auto messages = [&] { return limited ? limited_messages.text() : plain_messages.str(); };
  std::string qhull_options = options.qhull_options;
  if (limited) {
    // progress reports (and limit checks) every ~1000 facets, or 4 times before max_facets
    std::size_t every = 1000;
    if (options.max_facets != 0) every = std::clamp<std::size_t>(options.max_facets / 4, 1, 1000);
    qhull_options += " TF" + std::to_string(every);
  }
  try {
    orgQhull::Qhull qhull;
    qhull.setOutputStream(&qhull_stream);
    qhull.setErrorStream(&qhull_stream);
    limited_messages.attach(qhull.qh());
    qhull.runQhull("graspq", 6, static_cast<int>(contiguous.rows()), contiguous.data(), qhull_options.c_str());
    limited_messages.attach(nullptr);
    if (limited_messages.stopped() != ConvexHullStatus::kOk) {
      hull.status = limited_messages.stopped();
      hull.message = limited_messages.stopped() == ConvexHullStatus::kFacetLimit
                         ? "qhull stopped after " + std::to_string(limited_messages.facetsCreated()) +
                               " facets, more than the limit of " + std::to_string(options.max_facets)
                         : "qhull stopped at the time limit after " +
                               std::to_string(limited_messages.facetsCreated()) + " facets";
      hull.normals.resize(0, 6);
      hull.offsets.resize(0);
      return hull;
    }
    const orgQhull::QhullFacetList facets = qhull.facetList();
    hull.normals.resize(static_cast<Eigen::Index>(facets.count()), 6);
    hull.offsets.resize(static_cast<Eigen::Index>(facets.count()));
    Eigen::Index row = 0;
    for (const orgQhull::QhullFacet& facet : facets) {
      const orgQhull::QhullHyperplane plane = facet.hyperplane();
      const double* normal = plane.coordinates();
      for (int k = 0; k < 6; ++k) hull.normals(row, k) = normal[k];
      hull.offsets(row) = -plane.offset();  // qhull: n . x + offset <= 0 inside
      ++row;
    }
    if (options.want_vertices) {
      for (const orgQhull::QhullVertex& vertex : qhull.vertexList()) hull.vertices.push_back(vertex.point().id());
      std::sort(hull.vertices.begin(), hull.vertices.end());
    }
  } catch (const orgQhull::QhullError& error) {
    hull.status = ConvexHullStatus::kQhullError;
    // qhull writes its explanation to the error stream; what() holds only the code.
    const std::string detail = messages();
    hull.message = detail.empty() ? std::string(error.what()) : firstLines(detail, 3);
    hull.normals.resize(0, 6);
    hull.offsets.resize(0);
    hull.vertices.clear();
  }
  return hull;
}

}  // namespace graspq
