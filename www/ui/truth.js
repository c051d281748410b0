// How a view names what its errors are about: " against truth" when the log has a ground truth
// (summary.truth, issue 12), so that every title says so; nothing without one.

/** " against truth" or "" (to follow a title such as "North error"). */
export const againstTruth = (summary) => (summary?.truth ? ' against truth' : '');

/** "against truth" or `otherwise` (e.g. "about the reference"). */
export const aboutWhat = (summary, otherwise) => (summary?.truth ? 'against truth' : otherwise);
