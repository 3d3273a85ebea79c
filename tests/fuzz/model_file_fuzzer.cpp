// libFuzzer target: the model-file loader (tools/io/model_file.cpp, the crane-kind registry and
// the onshore loader behind it). Any input must either load or throw io::InputError with a
// one-line message (plus an optional hint line) that starts with the source name; anything else
// (a crash, a sanitizer report, another exception) is a finding. A model that loads must hold
// only finite numbers where the parameters document a finite quantity, and give valid criteria
// (its kind's defaults with the file's [objective] / [[constraint]] changes) in every variant.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "crane/aframe/aframe_crane.h"
#include "crane/onshore/onshore_crane.h"
#include "crane/telescopic/telescopic_crane.h"
#include "tools/io/input_error.h"
#include "tools/io/model_file.h"

namespace {

void Check(bool condition) {
  if (!condition) std::abort();
}

void CheckMessage(const rfekit::io::InputError& e) {
  const std::string what = e.what();
  Check(what.rfind("<fuzz>", 0) == 0);
  const std::string first = what.substr(0, what.find("\n  hint: "));
  Check(first.find('\n') == std::string::npos);
  Check(first.find(": error: ") != std::string::npos);
  Check(e.hint().find('\n') == std::string::npos);
}

void CheckBeam(const rfekit::rfe::BeamSpec& b) {
  Check(!b.sections.empty());
  Check(b.elements >= static_cast<int>(b.sections.size()));
  for (const auto& s : b.sections) {
    Check(std::isfinite(s.length) && s.length > 0.0);
    Check(std::isfinite(s.EI) && s.EI > 0.0);
    Check(std::isfinite(s.mass_per_length) && s.mass_per_length >= 0.0);
  }
  Check(std::isfinite(b.Length()));
  for (const auto& m : b.point_masses) {
    Check(m.position >= 0.0 && m.position <= b.Length() && std::isfinite(m.mass));
  }
}

void CheckOnshore(const rfekit::crane::onshore::OnshoreCraneParams& p) {
  CheckBeam(p.boom);
  Check(p.lift.t_A < p.lift.t_R && p.lift.t_R < p.lift.t_H && p.lift.t_H < p.lift.t_B);
  Check(p.integration.dt > 0.0 && p.integration.dt <= p.lift.t_B - p.lift.t_A);
  Check(p.integration.output_dt >= p.integration.dt);
  Check(std::isfinite(p.load.mass) && p.load.mass > 0.0);
  Check(static_cast<int>(p.torque_drive.initial.size()) == p.lift.n1 + p.lift.n2 + 1);
}

void CheckAFrame(const rfekit::crane::aframe::AFrameParams& p) {
  CheckBeam(p.boom);
  Check(std::isfinite(p.gravity) && p.gravity > 0.0);
  Check(p.frame.min_angle < p.frame.max_angle);
  Check(p.frame.angle >= p.frame.min_angle && p.frame.angle <= p.frame.max_angle);
  Check(std::isfinite(p.load.mass) && p.load.mass > 0.0);
  Check(std::isfinite(p.rope.EA) && p.rope.EA > 0.0 && p.rope.free_length > 0.0);
  Check(p.winch.radius > 0.0 && p.winch.inertia > 0.0 && p.winch.min_torque < p.winch.max_torque);
  Check(p.motion.duration > 0.0 && p.motion.gamma_intervals >= 1 && p.motion.alpha_intervals >= 1);
  Check(p.integration.dt > 0.0 && p.integration.dt <= p.motion.duration);
  Check(p.integration.output_dt >= p.integration.dt);
}

// The telescopic crane: the checked parameters, and the rigid model they build (cheap: no boom
// discretisation) starts from a finite state with a finite derivative.
void CheckTelescopic(const rfekit::crane::telescopic::TelescopicCrane& crane) {
  const rfekit::crane::telescopic::TelescopicParams& p = crane.Params();
  Check(std::isfinite(p.BoomLength()) && p.BoomLength() > 0.0);
  Check(p.slewing.foot.allFinite() && std::isfinite(p.slewing.target));
  Check(p.motion.t_R > 0.0 && p.motion.t_R < p.motion.t_H && p.motion.t_H < p.motion.T);
  Check(p.motion.observation > 0.0 && p.motion.n1 >= 1 && p.motion.n2 >= 1);
  Check(p.integration.dt > 0.0 && p.integration.dt <= p.motion.T);
  Check(p.integration.output_dt >= p.integration.dt);
  Check(std::isfinite(p.load.mass) && p.load.mass > 0.0 && p.rope.EA > 0.0 && p.rope.length > 0.0);
  rfekit::crane::ModelOptions rigid;
  rigid.form = rfekit::crane::BoomForm::kRigid;
  const auto model = crane.Build(rigid);
  const auto system = model->MakeSystem();
  Eigen::VectorXd x = model->InitialState(), xdot(x.size());
  Check(x.allFinite() && system->Derivative(0.0, x, xdot) && xdot.allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const rfekit::io::LoadedModel m = rfekit::io::LoadModelFromString(text, "<fuzz>");
    Check(m.crane != nullptr && m.source == "<fuzz>" && m.text == text);
    if (const auto* onshore =
            dynamic_cast<const rfekit::crane::onshore::OnshoreCrane*>(m.crane.get())) {
      Check(onshore->Kind() == "onshore");
      CheckOnshore(onshore->Params());
    } else if (const auto* aframe =
                   dynamic_cast<const rfekit::crane::aframe::AFrameCrane*>(m.crane.get())) {
      Check(aframe->Kind() == "aframe");
      CheckAFrame(aframe->Params());
    } else if (const auto* telescopic =
                   dynamic_cast<const rfekit::crane::telescopic::TelescopicCrane*>(m.crane.get())) {
      Check(telescopic->Kind() == "telescopic");
      CheckTelescopic(*telescopic);
    } else {
      Check(false);  // a kind this harness does not know: add its invariants here
    }
    // The loader validated the criteria in every variant: asking for them again cannot fail.
    for (const std::string& variant : m.crane->Variants()) {
      const rfekit::crane::Criteria c = m.crane->CriteriaFor(variant);
      Check(std::isfinite(c.t_end));
    }
  } catch (const rfekit::io::InputError& e) {
    CheckMessage(e);
  }
  try {
    CheckBeam(rfekit::io::LoadBeamSpecFromString(text, "<fuzz>"));
  } catch (const rfekit::io::InputError& e) {
    CheckMessage(e);
  }
  return 0;
}
