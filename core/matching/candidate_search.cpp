#include "core/matching/candidate_search.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace vti::matching {

namespace detail {

SideFloors SideFloors::of(const CpuMatcherOptions& opt, SearchSide side, double noise_right) {
  SideFloors f;
  if (side == SearchSide::kRgb) {
    f.centre_gradient = opt.min_tir_gradient;
    f.centre_floor = std::max(opt.min_tir_gradient, 0.0);
  } else {
    // A dark frame's noise must not pass as the RGB edge a thermal edge is matched to.
    f.centre_gradient = opt.min_gradient;
    f.centre_floor = std::max(opt.min_gradient, opt.noise_snr_rgb > 0 ? opt.noise_snr_rgb * noise_right : 0.0);
  }
  return f;
}

CandidateSearch::CandidateSearch(const PreparedImage& left, const PreparedImage& right, double d_min, double d_max,
                                 const CpuMatcherOptions& opt, SearchSide side, const CandidateWindow* window, bool details)
    : left_(left), right_(right), opt_(opt), window_(window), windowed_(window && window->centre), details_(details),
      floors_(SideFloors::of(opt, side, right.noise_sigma)), layout_(*left.descriptor), n_(left.descriptor->size()),
      W_(left.image.cols), H_(left.image.rows), r_(left.descriptor->radius()), dlo_all_(static_cast<int>(std::ceil(d_min))),
      dhi_all_(static_cast<int>(std::floor(d_max))), cos2_min_(std::cos(2.0 * opt.max_orientation_diff_deg * M_PI / 180.0)),
      clip_check_(opt.max_clipped_fraction < 1.0), left_row_(*left.descriptor, layout_), right_row_(*right.descriptor, layout_),
      dl_(n_), dr_(n_) {
  // The prepared images' clipped integrals when they were built with this clip level.
  auto clipped_of = [&](const PreparedImage& p) {
    return !p.clipped_integral.empty() && p.clipped_level == opt.clip_level ? p.clipped_integral
                                                                             : integral_of_mask(p.image >= opt.clip_level);
  };
  if (details || clip_check_) {
    sat_l_ = clipped_of(left);
    sat_r_ = clipped_of(right);
  }
  if (details) {
    dark_l_ = integral_of_mask(left.image <= 5);
    dark_r_ = integral_of_mask(right.image <= 5);
  }
}

VTI_INLINE_INTO_CLONES double CandidateSearch::box_fraction(const cv::Mat& ii, int x, int y) const {
  const int x0 = std::max(0, x - r_), y0 = std::max(0, y - r_), x1 = std::min(W_, x + r_ + 1), y1 = std::min(H_, y + r_ + 1);
  const int s = ii.at<int>(y1, x1) - ii.at<int>(y0, x1) - ii.at<int>(y1, x0) + ii.at<int>(y0, x0);
  return s / double(std::max(1, (x1 - x0) * (y1 - y0)));
}

// The gates in order; the first that does not pass decides the fate. Direct calls, so that
// every gate inlines into match_prepared's SIMD clones.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::run(const cv::Point& p, RectifiedMatch* match, CandidateTrace* trace) {
  begin(p);
  CandidateFate fate = gate_descriptor();
  if (fate == CandidateFate::kAccepted) fate = gate_range();
  if (fate == CandidateFate::kAccepted) fate = gate_score();
  if (fate == CandidateFate::kAccepted) fate = gate_best_inside();
  if (fate == CandidateFate::kAccepted) fate = gate_uniqueness();
  if (fate == CandidateFate::kAccepted) fate = gate_clipped();
  if (fate == CandidateFate::kAccepted) fate = gate_curvature();
  if (fate == CandidateFate::kAccepted) fate = gate_match_descriptor();
  if (fate == CandidateFate::kAccepted) fate = gate_tir_centre();
  if (fate == CandidateFate::kAccepted) fate = gate_split();
  if (fate == CandidateFate::kAccepted) fate = gate_left_right();
  if (fate == CandidateFate::kAccepted) {
    match->disparity = disparity_;
    match->left = Vec2(p.x, p.y);
    match->right = Vec2(p.x - disparity_, p.y);
    match->score = cur_.score;
    match->uniqueness = cur_.uniqueness;
  }
  if (trace) {
    *trace = cur_;
    trace->left = Vec2(p.x, p.y);
    trace->disparity = trace_d_;
    trace->fate = fate;
  }
  return fate;
}

VTI_INLINE_INTO_CLONES void CandidateSearch::begin(const cv::Point& p) {
  p_ = p;
  cur_ = CandidateTrace{};
  centre_ = disparity_ = trace_d_ = NAN;
  const float gx = left_.gx.at<float>(p.y, p.x), gy = left_.gy.at<float>(p.y, p.x);
  cur_.gradient = ranked_gradient(gx, gy);
  cur_.noise_left = left_.noise_sigma;
  cur_.noise_right = right_.noise_sigma;
  cur_.rgb_gradient = std::hypot(gx, gy);
  if (details_) {
    cur_.rgb_sat = box_fraction(sat_l_, p.x, p.y);
    cur_.rgb_dark = box_fraction(dark_l_, p.x, p.y);
  }
}

// The candidate's own descriptor (the left row is loaded only for the left-right check, which
// few candidates reach: extract() equals extract_row()).
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_descriptor() {
  if (!windowed_) right_row_.load(p_.y);
  const DenseDescriptor& L = *left_.descriptor;
  energy_left_ = L.valid(p_.x, p_.y) ? L.extract(p_.x, p_.y, dl_.data()) : 0.f;
  return energy_left_ > 0 ? CandidateFate::kAccepted : CandidateFate::kNoDescriptor;
}

// The disparities whose right pixel has a full descriptor, within the window when there is one.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_range() {
  dlo_ = std::max(dlo_all_, p_.x - (W_ - 1 - r_));
  dhi_ = std::min(dhi_all_, p_.x - r_);
  if (windowed_) {
    centre_ = window_->centre(p_.x, p_.y);
    cur_.window_centre = centre_;
    if (!std::isfinite(centre_)) return CandidateFate::kNoWindow;
    dlo_ = std::max(dlo_, static_cast<int>(std::floor(centre_ - window_->radius_px)));
    dhi_ = std::min(dhi_, static_cast<int>(std::ceil(centre_ + window_->radius_px)));
  }
  return dhi_ - dlo_ < 2 ? CandidateFate::kRangeEdge : CandidateFate::kAccepted;
}

// The row search (cost_[0][i] belongs to d = dlo + i) and its best's similarity.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_score() {
  if (windowed_) right_row_.load_span(p_.y, p_.x - dhi_, p_.x - dlo_);
  nd_ = dhi_ - dlo_ + 1;
  cost_[0].resize(nd_);
  dots_.resize(static_cast<size_t>(kParts) * nd_);
  costs_along_row(dl_.data(), right_row_, n_, right_.inner.ptr<uint8_t>(p_.y), p_.x - dhi_, nd_, dots_.data(), cost_[0].data());
  best_ = best_of(cost_[0].data(), nd_);
  trace_d_ = dlo_ + best_.best;
  return 1.0 - best_.cost < opt_.min_score ? CandidateFate::kScore : CandidateFate::kAccepted;
}

VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_best_inside() {
  if (details_) record_minima(cost_[0].data(), nd_, dlo_, &cur_);
  return best_.best == 0 || best_.best == nd_ - 1 ? CandidateFate::kRangeEdge : CandidateFate::kAccepted;
}

VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_uniqueness() {
  const double uniq = best_.second / std::max(best_.cost, 1e-6);
  cur_.score = 1.0 - best_.cost;
  cur_.uniqueness = uniq;
  return uniq < opt_.uniqueness_ratio ? CandidateFate::kUniqueness : CandidateFate::kAccepted;
}

// A clipped (saturated) region has no structure of its own: its outline is where the sensor ran
// out of range (glare, lamps, hot reflections), which the other modality does not share. Such
// windows match on the outline at the wrong place.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_clipped() {
  d1_ = dlo_ + best_.best;
  if (!clip_check_) return CandidateFate::kAccepted;
  const double cl = box_fraction(sat_l_, p_.x, p_.y), cr = box_fraction(sat_r_, p_.x - d1_, p_.y);
  return cl > opt_.max_clipped_fraction || cr > opt_.max_clipped_fraction ? CandidateFate::kClipped : CandidateFate::kAccepted;
}

// Sub-pixel disparity: a parabola on the integer costs, or the fine search on interpolated
// descriptors; the fine cost's curvature at its minimum.
VTI_INLINE_INTO_CLONES void CandidateSearch::refine() {
  const float* c = cost_[0].data();
  disparity_ = d1_ + subpixel(c, nd_, best_.best);
  if (opt_.subpixel_step > 0) {
    const FineResult f = fine_disparity(dl_.data(), n_, right_, p_.x, p_.y, d1_, opt_.subpixel_step, fine_scratch_);
    disparity_ = f.disparity;
    cur_.fine_cost = f.cost;
    cur_.curvature = f.curvature;
  } else {
    const int b = best_.best;
    cur_.curvature = b > 0 && b < nd_ - 1 ? c[b - 1] - 2.0 * c[b] + c[b + 1] : NAN;
  }
  trace_d_ = disparity_;
}

// A flat cost minimum fixes the disparity poorly (its sub-pixel position moves with small cost
// changes): the cost must rise at least this fast around it.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_curvature() {
  refine();
  return opt_.min_curvature > 0 && !(cur_.curvature >= opt_.min_curvature) ? CandidateFate::kCurvature : CandidateFate::kAccepted;
}

// The matched pixel must carry structure of its own: Fieldscale + CLAHE turns flat TIR into
// noise, which a normalised descriptor turns into full-strength random vectors.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_match_descriptor() {
  if (details_) {
    const int xi = std::clamp(static_cast<int>(std::lround(p_.x - disparity_)), 0, W_ - 1);
    cur_.tir_gradient = std::hypot(right_.gx.at<float>(p_.y, xi), right_.gy.at<float>(p_.y, xi));
    cur_.tir_sat = box_fraction(sat_r_, xi, p_.y);
    cur_.tir_dark = box_fraction(dark_r_, xi, p_.y);
  }
  const int xr = p_.x - d1_;
  if (!right_row_.ok(xr)) return CandidateFate::kMatchDescriptor;
  right_row_.copy(xr, dr_.data());
  return CandidateFate::kAccepted;
}

// The edge the candidate sits on must exist in the other image at the match, with the same
// orientation modulo pi (a window can match on its surroundings while its centre edge is one
// modality's paint; such matches are imprecise).
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_tir_centre() {
  if (!(floors_.centre_gradient > 0)) return CandidateFate::kAccepted;
  const int xi = static_cast<int>(std::lround(p_.x - disparity_));
  const float ax = left_.gx.at<float>(p_.y, p_.x), ay = left_.gy.at<float>(p_.y, p_.x);
  const float bx = right_.gx.at<float>(p_.y, xi), by = right_.gy.at<float>(p_.y, xi);
  const double na = ax * ax + ay * ay, nb = bx * bx + by * by;
  if (nb < floors_.centre_floor * floors_.centre_floor) return CandidateFate::kTirCentre;
  // cos of the doubled angle difference: polarity-free orientation agreement.
  const double c2 = ((ax * ax - ay * ay) * (bx * bx - by * by) + 4.0 * ax * ay * bx * by) / std::max(na * nb, 1e-9);
  return c2 < cos2_min_ ? CandidateFate::kTirCentre : CandidateFate::kAccepted;
}

// Depth-edge / mixed-window check: each half of the window must find the same disparity (a
// window straddling a depth edge sees two). The halves' costs are computed only for the few
// candidates that get this far.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_split() {
  if (!(opt_.split_tolerance_px > 0)) return CandidateFate::kAccepted;
  half_dots_along_row(dl_.data(), right_row_, layout_, p_.x - dhi_, nd_, dots_.data());
  float half_norm2_left[kParts];
  layout_.half_norm2(dl_.data(), half_norm2_left);
  // Right pixel x0 + j belongs to d = dhi - j. Branch-free (a select per disparity), so the loop
  // vectorises.
  const int x0 = p_.x - dhi_;
  const float* energy_right = right_row_.energy_row() + x0;
  const uint8_t* ok_right = right_.inner.ptr<uint8_t>(p_.y) + x0;
  double split_dev = 0;
  for (int k = 1; k < kParts; ++k) {
    cost_[k].resize(nd_);
    float* ck = cost_[k].data();
    const float nl = half_norm2_left[k];
    const float* nr = right_row_.norm2_row(k) + x0;
    const float* dk = dots_.data() + static_cast<size_t>(k) * nd_;
    for (int j = 0; j < nd_; ++j) {
      const float nn = nl * nr[j];
      const bool usable = ok_right[j] != 0 && energy_right[j] > 0 && nn > 1e-12f;
      ck[nd_ - 1 - j] = usable ? 1.f - dk[j] / std::sqrt(nn) : 1.f;
    }
    const int b = static_cast<int>(std::min_element(ck, ck + nd_) - ck);
    split_dev = std::max(split_dev, std::abs(dlo_ + b + subpixel(ck, nd_, b) - disparity_));
  }
  cur_.split_dev = split_dev;
  return split_dev > opt_.split_tolerance_px ? CandidateFate::kSplit : CandidateFate::kAccepted;
}

// Left-right consistency: the right pixel's best match along the left row, refined to sub-pixel
// like the forward match, must come back to the candidate.
VTI_INLINE_INTO_CLONES CandidateFate CandidateSearch::gate_left_right() {
  const int xr = p_.x - d1_;
  int elo = std::max(dlo_all_, r_ - xr), ehi = std::min(dhi_all_, W_ - 1 - r_ - xr);
  if (std::isfinite(centre_)) {
    elo = std::max(elo, static_cast<int>(std::floor(centre_ - window_->radius_px)));
    ehi = std::min(ehi, static_cast<int>(std::ceil(centre_ + window_->radius_px)));
  }
  if (ehi < elo) return CandidateFate::kLeftRight;
  const int ne = ehi - elo + 1;
  back_.assign(ne, 1.f);
  dots_.resize(std::max(dots_.size(), static_cast<size_t>(ne)));
  if (windowed_) left_row_.load_span(p_.y, xr + elo, xr + ehi);
  else left_row_.load(p_.y);
  dots_along_row(dr_.data(), left_row_, n_, xr + elo, ne, dots_.data());
  const uint8_t* okl = left_.inner.ptr<uint8_t>(p_.y);
  for (int d = elo; d <= ehi; ++d)
    if (okl[xr + d] && left_row_.ok(xr + d)) back_[d - elo] = 1.f - dots_[d - elo];
  const int b2 = static_cast<int>(std::min_element(back_.begin(), back_.end()) - back_.begin());
  const double d2 = elo + b2 + subpixel(back_.data(), ne, b2);
  cur_.lr_diff = std::abs(d2 - disparity_);
  return cur_.lr_diff > opt_.lr_tolerance_px ? CandidateFate::kLeftRight : CandidateFate::kAccepted;
}

}  // namespace detail

VTI_SIMD_CLONES std::vector<RectifiedMatch> match_prepared(const PreparedImage& left, const PreparedImage& right, double d_min,
                                                           double d_max, const CpuMatcherOptions& opt, int* candidates_out,
                                                           std::vector<CandidateTrace>* trace, TraceDetail detail,
                                                           const CandidateWindow* window, SearchSide side) {
  require(left.image.size() == right.image.size(), "match_rectified expects rectified images of one size");
  require(d_max >= d_min, "empty disparity range", {"", 0, "depth range"});
  for (const PreparedImage* p : {&left, &right})
    require(p->ngf_eps == opt.ngf_eps && p->ngf2_coarse_weight == opt.ngf2_coarse_weight,
            "match_prepared: an image was prepared with other descriptor settings than the options'");
  std::vector<cv::Point> own_candidates;
  if (!(window && window->candidates)) own_candidates = select_candidates(left, opt, side);
  const std::vector<cv::Point>& cand = window && window->candidates ? *window->candidates : own_candidates;
  if (candidates_out) *candidates_out = static_cast<int>(cand.size());
  if (trace) trace->clear();

  detail::CandidateSearch search(left, right, d_min, d_max, opt, side, window, trace && detail == TraceDetail::kFull);
  std::vector<detail::AcceptedMatch> accepted;
  CandidateTrace t;
  for (const auto& p : cand) {
    detail::AcceptedMatch a;
    const CandidateFate fate = search.run(p, &a.match, trace ? &t : nullptr);
    if (trace) trace->push_back(t);
    if (fate != CandidateFate::kAccepted) continue;
    a.window_centre = window && window->centre ? search.window_centre() : NAN;
    a.trace_index = trace ? trace->size() - 1 : 0;
    accepted.push_back(a);
  }
  const double window_radius = window && window->centre ? window->radius_px : 0.0;
  if (opt.coarse_tolerance_px > 0 && !accepted.empty()) detail::coarse_gate(left, right, d_min, d_max, opt, window_radius, &accepted, trace);
  if (opt.min_support > 0) detail::support_gate(opt, &accepted, trace);
  std::vector<RectifiedMatch> out;
  out.reserve(accepted.size());
  for (const auto& a : accepted) out.push_back(a.match);
  return out;
}

std::vector<RectifiedMatch> match_rectified(const cv::Mat& left, const cv::Mat& right, double d_min, double d_max,
                                            const CpuMatcherOptions& opt, int* candidates_out, const cv::Mat& valid_left,
                                            const cv::Mat& valid_right, std::vector<CandidateTrace>* trace) {
  // prepare_image checks each image's type, match_prepared their sizes.
  return match_prepared(prepare_image(left, valid_left, opt), prepare_image(right, valid_right, opt), d_min, d_max, opt, candidates_out,
                        trace);
}

}  // namespace vti::matching
