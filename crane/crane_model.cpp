#include "crane/crane_model.h"

namespace rfekit::crane {

const char* ToString(BoomForm form) {
  switch (form) {
    case BoomForm::kRigid: return "rigid";
    case BoomForm::kModal: return "modal";
    case BoomForm::kFull: return "full";
  }
  return "?";
}

bool ModelOptions::IsValid(std::string* error) const {
  std::string e;
  if (elements < 0) {
    e = "elements must be >= 0 (0 = boom.elements of the model), got " + std::to_string(elements);
  } else if (form == BoomForm::kModal && modes < 1) {
    e = "modes must be >= 1 for the modal form (use form rigid for m = 0), got " +
        std::to_string(modes);
  }
  if (error != nullptr) *error = e;
  return e.empty();
}

std::string FormName(BoomForm form, int modes, int elements) {
  switch (form) {
    case BoomForm::kRigid: return "rigid";
    case BoomForm::kModal: return "modal-" + std::to_string(modes);
    case BoomForm::kFull: return "full-" + std::to_string(elements);
  }
  return "unknown";
}

}  // namespace rfekit::crane
