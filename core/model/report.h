#pragma once
// The evaluation report (schema version 1), as JSON text.
#include <string>
#include <vector>

#include "model/analysis.h"
#include "model/document.h"

namespace shellforge {

// {"shellforge": 1, "model": ..., "ok": true, "time_s": ..., "surfaces": {...},
//  "operations": [...], "analysis": {...}, "exports": [...]} — see README "Report".
// `evaluation` is the evaluation of `model` (its operations[i] is what model.operations[i]
// did); `analysis` is summarizeAnalysis of both (listed when the model has an analysis).
std::string reportJson(const Model& model, const Evaluation& evaluation,
                       const std::vector<std::string>& exports, double totalSeconds,
                       const AnalysisSummary& analysis = {});
// {"shellforge": 1, "model": ..., "ok": false, "error": message}
std::string failureReportJson(const std::string& modelName, const std::string& message);

}  // namespace shellforge
