#include "texture/field_agreement.h"

#include <future>
#include <stdexcept>

#include "src/core/stats.h"
#include "texture/shading.h"

namespace terrainfo {

std::vector<std::vector<double>> ScaleFields(const std::vector<const std::vector<double>*>& fields,
                                             double clip_fraction) {
  std::vector<std::vector<double>> scaled;
  scaled.reserve(fields.size());
  for (const std::vector<double>* f : fields) scaled.push_back(ScaleToUnit(*f, clip_fraction));
  return scaled;
}

std::vector<FieldAgreement> CompareScaledFields(
    const std::vector<const std::vector<double>*>& fields,
    const std::vector<std::vector<double>>& references, double clip_fraction, bool parallel) {
  if (fields.size() != references.size())
    throw std::invalid_argument("CompareScaledFields: as many references as fields expected");
  std::vector<FieldAgreement> out(fields.size());
  auto compare = [&](size_t k) {
    const std::vector<double> scaled = ScaleToUnit(*fields[k], clip_fraction);
    out[k].spearman = SpearmanRank(scaled, references[k]);
    out[k].mad = MeanAbsDifference(scaled, references[k]);
  };
  if (!parallel) {
    for (size_t k = 0; k < fields.size(); ++k) compare(k);
    return out;
  }
  std::vector<std::future<void>> jobs;
  for (size_t k = 0; k < fields.size(); ++k)
    jobs.push_back(std::async(std::launch::async, compare, k));
  for (auto& j : jobs) j.get();
  return out;
}

}  // namespace terrainfo
