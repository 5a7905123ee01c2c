#include "vertebra/io/dense_csv.h"

#include "json_reader.h"

namespace vertebra {

std::string DenseCsvText(const DenseCheck& check) {
  std::string text = "t";
  for (int f = 0; f < kNumDenseFamilies; ++f)
    if (check.families[f].present) text += std::string(",") + DenseFamilyName(static_cast<DenseFamily>(f));
  text += "\n";
  for (size_t k = 0; k < check.samples.size(); ++k) {
    text += internal::Num(check.samples[k].t);
    for (int f = 0; f < kNumDenseFamilies; ++f)
      if (check.families[f].present) text += "," + internal::Num(check.values[k * kNumDenseFamilies + f]);
    text += "\n";
  }
  return text;
}

}  // namespace vertebra
