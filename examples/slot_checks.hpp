// SPDX-License-Identifier: MIT
// slot_checks.hpp: the slot drivers' ranges that depend on other options (option_checks.hpp
// checks each option's own): the screws and their openings against the slot's width, the side
// walls' taper, the gas inlets against its height and against the gas mesh's cells. Each refuses by the name of an
// option the user gave, with the range that option may take while the others stay as they are,
// before the library would refuse the same by its own parameter's name ('slot.screw_length',
// 'gas.inlets[0]').
#pragma once
#include <burden/core/error.hpp>
#include <burden/fluid/gas.hpp>
#include <burden/scenes/slot.hpp>

#include "option_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace examples {

/// The screws and their openings against the slot's width, the range scenes::SlotGeometry checks
/// (each screw length s in (o/2, w/2 - o/2), o the opening at its tip).
/// `screw_share`: the screw's default length over the width (when --screw-length is not given);
/// `diameter`: the option the default opening is 4 x of (when --opening is not given). Throws
/// ParameterError naming the first given option of --screw-length, --opening, the diameter,
/// --width that can make the slot fit, with the range it may take while the others stay.
inline void check_slot(const Setting& width, const Setting& screw, const Setting& opening, const Setting& diameter,
                       double screw_share) {
  const double w = width.value, s = screw.value, o = opening.value;
  if (!burden::Range::open(0.5 * o, 0.5 * w - 0.5 * o).contains(s)) {
    const std::string rule = "each screw must reach past half the opening at its tip and stop half an opening "
                             "short of the slot's middle";
    const auto others = [&](const Setting& a, const char* an, const Setting& b, const char* bn) {
      return " (" + a.str(an, "m") + "; " + b.str(bn, "m") + "): " + rule;
    };
    const double o_max = std::min(2 * s, w - 2 * s);
    if (screw.given && 0.5 * o < 0.5 * w - 0.5 * o)
      refuse(screw, "m", "does not fit the slot" + others(opening, "openings", width, "width"),
             describe(burden::Range::open(0.5 * o, 0.5 * w - 0.5 * o), "m"));
    if (opening.given && o_max > 0)
      refuse(opening, "m", "does not fit the slot" + others(screw, "screws", width, "width"),
             describe(burden::Range::open(0, o_max), "m"));
    if (diameter.given && !opening.given && o_max > 0)
      refuse(diameter, "m", "makes the openings at the screw tips (4 d = " + num(o) + " m) too wide for the slot" +
                                others(screw, "screws", width, "width"),
             describe(burden::Range::open(0, o_max / 4), "m"));
    // a wider slot: w > 2 s + o for a given screw length, else (s = share x w) both share x w > o / 2
    // and (0.5 - share) w > o / 2
    if (width.given && (!screw.given || s > 0.5 * o))
      refuse(width, "m", "leaves no room for the screws and their openings" + others(screw, "screws", opening, "openings"),
             describe(burden::Range::open(screw.given ? 2 * s + o : 0.5 * o / std::min(screw_share, 0.5 - screw_share),
                                          INFINITY),
                      "m"));
    throw burden::ParameterError(width.option.substr(2), "the screws do not fit the slot (" + screw.str("screws", "m") +
                                                             "; " + opening.str("openings", "m") + "; " +
                                                             width.str("width", "m") + "): " + rule + "; allowed: screws in " +
                                                             "(o/2, w/2 - o/2) = (" + num(0.5 * o) + ", " +
                                                             num(0.5 * w - 0.5 * o) + ") m");
  }
}

/// The gas inlets against the slot's height (scenes::SlotGeometry::gas_inlets: each opening,
/// inlet-width high around inlet-height, within the side walls from the floor to the height).
inline void check_inlets(const Setting& height, const Setting& inlet_height, const Setting& inlet_width) {
  const double H = height.value, c = inlet_height.value, iw = inlet_width.value;
  if (burden::Range::closed(0.5 * iw, H - 0.5 * iw).contains(c)) return;
  const auto why = [&](const Setting& a, const char* an, const Setting& b, const char* bn) {
    return "puts the side-wall gas inlets out of the walls, which reach from the floor to the slot's height (" +
           a.str(an, "m") + "; " + b.str(bn, "m") + ")";
  };
  if (inlet_height.given && iw <= H)
    refuse(inlet_height, "m", why(inlet_width, "each inlet", height, "height"),
           describe(burden::Range::closed(0.5 * iw, H - 0.5 * iw), "m"));
  const double iw_max = 2 * std::min(c, H - c);
  if (inlet_width.given && iw_max > 0)
    refuse(inlet_width, "m", why(inlet_height, "inlets centred at", height, "height"),
           describe(burden::Range::left_open(0, iw_max), "m"));
  if (height.given && c >= 0.5 * iw)
    refuse(height, "m", why(inlet_height, "inlets centred at", inlet_width, "each inlet"),
           describe({c + 0.5 * iw, INFINITY, false, true}, "m"));
  throw burden::ParameterError(inlet_height.option.substr(2), "the gas inlets do not fit the side walls (" +
                                                                  inlet_width.str("each inlet", "m") + "; " +
                                                                  inlet_height.str("centred at", "m") + "; " +
                                                                  height.str("height", "m") + ")");
}

/// The gas inlets on the slot's gas mesh: fluid::GasSolver refuses ('gas.inlets[0]') an inlet
/// that holds the centre of no open boundary face. A tapered side wall masks the boundary cells
/// it leans over, and an inlet narrower than a cell may fall between two face centres.
struct InletMesh {
  burden::scenes::SlotGeometry geometry;
  burden::scenes::SlotInlets inlets;
  int nx, ny;

  /// Whether the inlets hold an open face with the side walls leaning in by `taper`, m (at most
  /// 0.45 x width), asked of the library's own mesh and gas solver.
  bool open(double taper) const {
    burden::scenes::SlotGeometry g = geometry;
    g.taper = taper;
    burden::fluid::GasSettings gs;
    gs.inlets = g.gas_inlets(inlets);
    try {
      burden::fluid::GasSolver<2> check(g.gas_mesh(nx, ny), gs);
    } catch (const burden::ParameterError& e) {
      if (e.parameter().rfind("gas.inlets", 0) != 0) throw;
      return false;
    }
    return true;
  }
  std::string str() const {
    return "the gas inlets, " + num(inlets.width) + " m high around " + num(inlets.height) + " m, on the gas mesh's " +
           num(geometry.width / nx) + " m x " + num(geometry.height / ny) + " m cells";
  }
};

/// The side walls' taper: at most 0.45 x width (scenes::SlotGeometry), and with the gas on
/// (`mesh`) no more than leaves the inlets an open cell (the largest such, by bisection on
/// InletMesh::open). Inlets closed whatever the taper are left to check_inlet_cells.
inline void check_taper(const Setting& taper, const Setting& width, const InletMesh* mesh) {
  const double t = taper.value, geometric = 0.45 * width.value;
  const bool fits = t <= geometric;
  if (fits && (!mesh || mesh->open(t))) return;
  double hi = geometric;
  if (mesh && mesh->open(0)) {
    if (!mesh->open(hi)) {  // the taper that opens them is [0, t_max]: keep lo open, hi closed
      double lo = 0;
      for (int k = 0; k < 50; ++k) (mesh->open(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
      hi = lo;
    }
  } else if (fits) {
    return;
  }
  const std::string why = fits ? "closes the side-wall cells the gas inlets open into (" + mesh->str() + ")"
                               : "leans each side wall in by more than 0.45 x the width (" + width.str("width", "m") + ")" +
                                     (hi < geometric ? " and than leaves open cells to " + mesh->str() : "");
  refuse(taper, "m", why, describe(burden::Range::closed(0, hi), "m"));
}

/// The gas inlets on open cells whatever the taper (check_taper came first): refused by
/// --inlet-width (the least that reaches a face centre), else by the first of --inlet-height,
/// --height, --width, --inlet-width, --taper given.
inline void check_inlet_cells(const InletMesh& mesh, const Setting& taper, const Setting& inlet_height,
                              const Setting& inlet_width, const Setting& height, const Setting& width) {
  if (mesh.open(taper.value)) return;
  const std::string why = "leaves no open face to " + mesh.str();
  // an inlet must reach the nearest face centre, (j + 1/2) h up the side
  const double hy = mesh.geometry.height / mesh.ny, c = mesh.inlets.height;
  const double j = std::clamp(std::round(c / hy - 0.5), 0.0, double(mesh.ny - 1));
  const double reach = 2 * std::abs(c - (j + 0.5) * hy);
  if (inlet_width.given && inlet_width.value < reach)
    refuse(inlet_width, "m", why, describe({reach, INFINITY, false, true}, "m"));
  for (const Setting* s : {&inlet_height, &height, &width, &inlet_width, &taper})
    if (s->given) refuse(*s, "m", why, "a value that puts the inlets on open cells");
  throw burden::ParameterError(inlet_height.option.substr(2), "the slot " + why);
}

}  // namespace examples
