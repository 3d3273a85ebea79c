#include "crane/crane_definition.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rfekit::crane {

void CriteriaOverrides::ApplyTo(Criteria* criteria, const ChannelTable& outputs) const {
  if (objective) criteria->objective = *objective;
  for (const ConstraintOverride& o : constraints) {
    auto it = criteria->constraints.begin();
    while (it != criteria->constraints.end() && it->name != o.name) ++it;
    if (o.remove) {
      if (it != criteria->constraints.end()) criteria->constraints.erase(it);
      continue;
    }
    ConstraintSpec* c = nullptr;
    const bool added = it == criteria->constraints.end();
    if (!added) {
      c = &*it;
    } else {
      if (!o.functional || !o.bound || !o.limit) {
        throw std::invalid_argument("constraint '" + o.name +
                                    "': a new constraint needs its functional, channel and a "
                                    "bound (max or min)");
      }
      criteria->constraints.push_back(ConstraintSpec{});
      c = &criteria->constraints.back();
      c->name = o.name;
    }
    if (o.functional) {
      c->functional = *o.functional;
      if (const auto i = outputs.Find(o.functional->channel)) {
        c->unit = o.functional->ValueUnit(outputs[*i].unit);
      }
    }
    if (o.bound) c->bound = *o.bound;
    if (o.limit) c->limit = *o.limit;
    if (o.scale) c->scale = *o.scale;
    if (o.tolerance) c->tolerance = *o.tolerance;
    if (o.margin) c->margin = *o.margin;
    if (o.description) c->description = *o.description;
    // A new constraint without its own scale measures violations in 5 % of its limit (as the
    // kinds' defaults do), or in the value's unit when the limit is 0.
    if (added && !o.scale) c->scale = c->limit != 0.0 ? 0.05 * std::abs(c->limit) : 1.0;
  }
}

Criteria CraneDefinition::CriteriaFor(std::string_view variant) const {
  Criteria c = DefaultCriteria(ResolveVariant(variant));
  overrides_.ApplyTo(&c, Outputs());
  c.Validate(Outputs());
  return c;
}

DriveProblem CraneDefinition::Problem(const CraneModel& model) const {
  DriveProblem p = DefaultProblem(model);
  overrides_.ApplyTo(&p.criteria, model.Outputs());
  p.criteria.Validate(model.Outputs());
  return p;
}

std::vector<PlausibilityNote> CraneDefinition::Plausibility() const {
  return Boom() != nullptr ? BoomPlausibility(*Boom(), 9.81) : std::vector<PlausibilityNote>{};
}

bool CraneDefinition::HasForm(BoomForm form) const {
  const std::vector<BoomForm> forms = Forms();
  return std::find(forms.begin(), forms.end(), form) != forms.end();
}

std::string CraneDefinition::ResolveVariant(std::string_view variant) const {
  const std::vector<std::string> variants = Variants();
  if (variant.empty()) return variants.front();
  for (const std::string& v : variants) {
    if (v == variant) return v;
  }
  std::string known;
  for (const std::string& v : variants) known += (known.empty() ? "" : ", ") + v;
  throw std::invalid_argument("variant '" + std::string(variant) + "' is not one of the " +
                              std::string(Kind()) + " crane's: " + known);
}

}  // namespace rfekit::crane
