#pragma once
/// \file controller.hpp
/// One run-time handle for any of the four laws, with run-time sizes: what a simulator or a
/// scenario file drives when the law is chosen by name. It holds the law by value (no
/// virtual dispatch, no heap per step) and gives every law the MB input, the superset: TJ,
/// MTJ and TMTJ read only its task part (e, edot, J). For 2 and 3 joints it runs the
/// compile-time-sized law behind the same run-time-sized Input and Output; a caller that
/// knows the size at compile time can fill that law's own input in place (`fixed<K>()`).

#include <optional>
#include <type_traits>
#include <utility>
#include <string_view>
#include <variant>

#include "tmtj/control/mb.hpp"
#include "tmtj/control/mtj.hpp"
#include "tmtj/control/tj.hpp"
#include "tmtj/control/tmtj.hpp"

namespace tmtj {

/// The four laws, named as in scenario files and outputs: "tj", "mtj", "tmtj", "mb".
enum class LawKind { tj, mtj, tmtj, mb };

constexpr std::string_view to_string(LawKind k) noexcept {
  switch (k) {
    case LawKind::tj: return TjLaw<>::kName;
    case LawKind::mtj: return MtjLaw<>::kName;
    case LawKind::tmtj: return TmtjLaw<>::kName;
    case LawKind::mb: return MbLaw<>::kName;
  }
  return "unknown";
}

/// The kind named `name`, or nothing.
constexpr std::optional<LawKind> parse_law_kind(std::string_view name) noexcept {
  for (LawKind k : {LawKind::tj, LawKind::mtj, LawKind::tmtj, LawKind::mb})
    if (to_string(k) == name) return k;
  return std::nullopt;
}

/// The law held by a `Controller`, with run-time sizes.
using AnyLaw = std::variant<TjLaw<>, MtjLaw<>, TmtjLaw<>, MbLaw<>>;

class Controller {
 public:
  using Input = MbInput<Dynamic, Dynamic>;
  using Output = LawOutput<Dynamic, Dynamic>;
  using Law = AnyLaw;

  /// Holds `law`. For N = M = 2 or 3 (the chapter's fixed-base and mobile-base robots) it
  /// holds the same law with compile-time sizes instead, built from the same parameters:
  /// the step then runs the fixed-size arithmetic (no run-time-size loops, about half the
  /// time of the dynamic-size step) behind the same run-time-sized Input and Output.
  explicit Controller(Law law) : impl_(choose(std::move(law))) {}

  /// One control period of the held law. noexcept, allocation-free.
  Status update(const Input& in, Output& out) noexcept {
    return std::visit([&](auto& held) noexcept { return held.update(in, out); }, impl_);
  }
  /// The law with compile-time sizes K x K and its own fixed-size input and output.
  /// `update(din, dout)` checks the run-time sizes, copies the input in (e, edot, J; MB also
  /// xddot_des, H, C, Jdot qdot) and the output back. A caller that knows K at compile time
  /// can instead fill `in` in place, call `update()` and read `out` (see `fixed<K>()`).
  template <int K>
  struct FixedHeld {
    std::variant<TjLaw<K, K>, MtjLaw<K, K>, TmtjLaw<K, K>, MbLaw<K, K>> law;
    MbInput<K, K> in{};    ///< the input update() reads; TJ, MTJ and TMTJ read e, edot, J
    LawOutput<K, K> out{};  ///< the output update() writes

    /// One control period on `in`, into `out`. noexcept, allocation-free.
    Status update() noexcept {
      return std::visit(
          [&](auto& l) noexcept -> Status {
            if constexpr (std::is_same_v<std::decay_t<decltype(l)>, MbLaw<K, K>>) return l.update(in, out);
            else return l.update(static_cast<const TaskInput<K, K>&>(in), out);
          },
          law);
    }

    Status update(const Input& din, Output& dout) noexcept {
      const bool mb = law.index() == 3;
      if (din.e.size() != K || din.edot.size() != K || din.J.rows() != K || din.J.cols() != K ||
          dout.Q.size() != K || dout.F.size() != K || dout.Kt.size() != K ||
          (mb && (din.xddot_des.size() != K || din.H.rows() != K || din.H.cols() != K ||
                  din.C.size() != K || din.jdot_qdot.size() != K))) {
        dout.Q.setZero();
        dout.F.setZero();
        dout.Kt.setZero();
        return Status::SizeMismatch;
      }
      in.e = din.e;
      in.edot = din.edot;
      in.J = din.J;
      if (mb) {
        in.xddot_des = din.xddot_des;
        in.H = din.H;
        in.C = din.C;
        in.jdot_qdot = din.jdot_qdot;
      }
      const Status s = update();
      dout.Q = out.Q;
      dout.F = out.F;
      dout.Kt = out.Kt;
      return s;
    }
  };

  /// The held law with compile-time sizes K x K (N = M = K = 2 or 3), or nullptr. Filling
  /// its `in` in place and calling its `update()` skips the run-time size checks and the
  /// copies of update(in, out): the Simulation's step does so for the chapter's robots.
  template <int K>
  FixedHeld<K>* fixed() noexcept {
    return std::get_if<FixedHeld<K>>(&impl_);
  }
  /// f(law) on the held law, whichever its sizes.
  template <typename F>
  decltype(auto) visit_law(F&& f) const {
    return std::visit([&](const auto& held) -> decltype(auto) { return std::visit(f, held.law); }, impl_);
  }
  template <typename F>
  decltype(auto) visit_law(F&& f) {
    return std::visit([&](auto& held) -> decltype(auto) { return std::visit(f, held.law); }, impl_);
  }

  void reset() noexcept {
    visit_law([](auto& law) noexcept { law.reset(); });
  }
  LawKind kind() const noexcept {
    return std::visit([](const auto& held) noexcept { return static_cast<LawKind>(held.law.index()); },
                      impl_);
  }
  std::string_view name() const noexcept { return to_string(kind()); }
  /// Whether the law reads the model terms (H, C, Jdot qdot, xddot_des): MB only.
  bool needs_dynamics() const noexcept { return kind() == LawKind::mb; }
  Eigen::Index joints() const noexcept {
    return visit_law([](const auto& law) noexcept { return law.joints(); });
  }
  Eigen::Index task_dim() const noexcept {
    return visit_law([](const auto& law) noexcept { return law.task_dim(); });
  }
  /// Whether the held law has compile-time sizes (N = M = 2 or 3).
  bool fixed_size() const noexcept { return impl_.index() != 0; }
  /// (M x 1) MTJ's and TMTJ's stored command F_{t-dt}; empty for TJ and MB. A copy (it
  /// allocates): for inspection, not for the real-time loop.
  Eigen::VectorXd stored_command() const {
    return visit_law([](const auto& law) -> Eigen::VectorXd {
      if constexpr (requires { law.stored_command(); }) return law.stored_command();
      return {};
    });
  }
  Input make_input() const { return make_mb_input<Input>(joints(), task_dim()); }
  Output make_output() const { return make_law_output<Output>(joints(), task_dim()); }

 private:
  /// The law with run-time sizes: the step passes the input straight through.
  struct DynamicHeld {
    AnyLaw law;
    Status update(const Input& in, Output& out) noexcept {
      return std::visit(
          [&](auto& l) noexcept -> Status {
            if constexpr (std::is_same_v<std::decay_t<decltype(l)>, MbLaw<>>) return l.update(in, out);
            else return l.update(static_cast<const TaskInput<>&>(in), out);
          },
          law);
    }
  };

  using Impl = std::variant<DynamicHeld, FixedHeld<2>, FixedHeld<3>>;

  /// The fixed-size twin of a run-time-sized law (same parameters, so the same checks pass).
  template <int K>
  static FixedHeld<K> to_fixed(const AnyLaw& law) {
    FixedHeld<K> held{std::visit(
        [](const auto& l) -> decltype(FixedHeld<K>::law) {
          using Source = std::decay_t<decltype(l)>;
          const auto& p = l.params();
          if constexpr (std::is_same_v<Source, TjLaw<>>) {
            return TjLaw<K, K>({p.kp, p.kd});
          } else if constexpr (std::is_same_v<Source, MtjLaw<>>) {
            return MtjLaw<K, K>({p.kp, p.kd, p.e_max, p.edot_max});
          } else if constexpr (std::is_same_v<Source, TmtjLaw<>>) {
            return TmtjLaw<K, K>({p.kp, p.kd, p.r, p.s, p.filter, p.cutoff_hz, p.dt});
          } else {
            using Form = typename MbLaw<K, K>::Form;  // the same enumerators, another type
            return MbLaw<K, K>({p.kp, p.kd, static_cast<Form>(p.form), p.min_rcond});
          }
        },
        law)};
    return held;
  }

  static Impl choose(AnyLaw law) {
    const auto [n, m] = std::visit([](const auto& l) { return std::pair(l.joints(), l.task_dim()); }, law);
    if (n == 2 && m == 2) return to_fixed<2>(law);
    if (n == 3 && m == 3) return to_fixed<3>(law);
    return DynamicHeld{std::move(law)};
  }

  Impl impl_;
};

}  // namespace tmtj
