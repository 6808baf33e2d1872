// SPDX-License-Identifier: MIT
// burden: particle-fluid-particle conduction, eq. 3.19, as a heat mechanism (heat/terms.hpp'
// term::near). SI units (m, W/(m K), W/K).
//
// The physics is one kernel, pfp_closed_form (heat/pfp_kernel.hpp, with the reference quadrature
// and the model's choices). The engine asks for G at every near pair and update, so by default the
// mechanism evaluates it from a table per pair of materials (heat/pfp_table.hpp: within 4e-7 of
// the closed form, about 4 times faster), built when the materials or the gas conductivity change;
// `tabulated = false` gives the closed form for every pair, and a pair whose lambda the table does
// not take (particles conducting worse than the gas) gets it anyway.
#pragma once
#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

#include "../core/material.hpp"
#include "pfp_kernel.hpp"
#include "pfp_table.hpp"
#include "terms.hpp"

namespace burden::heat {

struct ParticleFluidParticle {
  using term = heat::term::near;
  static constexpr std::string_view name = "pfp";
  /// Tables per material pair (true) or the closed form for every pair.
  bool tabulated = true;

  /// G of eq. 3.19, W/K, in closed form.
  double conductance(const PfpInput& in) const noexcept { return pfp_closed_form(in); }

  // ---- the engine's calls (heat/terms.hpp) ----

  /// Pairs beyond 2H = R are neglected, so none conducts beyond a centre distance of
  /// r_i + r_j + R (the factor keeps 2H = R itself inside).
  static double reach(double ri, double rj) noexcept { return (ri + rj + pair_radius(ri, rj)) * (1.0 + 1e-12); }

  /// One table per pair of materials for this gas conductivity, shared by the copies of the
  /// mechanism (the last good state's).
  void prepare(const MaterialTable& mat, double k_f) {
    auto t = std::make_shared<Tables>();
    t->materials = mat.size();
    t->index.assign(t->materials * t->materials, -1);
    if (tabulated)
      for (std::size_t a = 0; a < mat.size(); ++a)
        for (std::size_t b = a; b < mat.size(); ++b) {
          const double lambda = k_f * (1.0 / mat[a].conductivity + 1.0 / mat[b].conductivity);
          if (!(lambda > 0.0 && lambda <= 2.0)) continue;  // the closed form's quadrature takes these
          t->index[a * t->materials + b] = t->index[b * t->materials + a] = static_cast<int>(t->tables.size());
          t->tables.emplace_back(lambda);
        }
    tables_ = std::move(t);
  }

  double near(const PairView& q) const noexcept {
    const double R = q.R, H = 0.5 * (q.dist - q.ri - q.rj);
    if (tabulated && tables_ && q.ai < tables_->materials && q.aj < tables_->materials) {
      const int t = tables_->index[q.ai * tables_->materials + q.aj];
      // the table assumes the Hertz contact radius sqrt(R |H|), the engine's (R* = R/2)
      if (t >= 0) return tables_->tables[static_cast<std::size_t>(t)].conductance(R, H, q.gas.eps, q.k_f);
    }
    return conductance(PfpInput{R, H, q.contact_radius, q.gas.eps, q.mi->conductivity, q.mj->conductivity, q.k_f});
  }

 private:
  struct Tables {
    std::size_t materials = 0;
    std::vector<int> index;  ///< table of each material pair, -1: the closed form
    std::vector<PfpTable> tables;
  };
  std::shared_ptr<const Tables> tables_;
};

}  // namespace burden::heat
