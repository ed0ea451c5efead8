// What `maintbot run` shows while a campaign runs (issue 23): a bar on a terminal, one line per
// finished trial otherwise, or one JSON object per line for machines. Always on stderr, so that
// `--json` keeps stdout one document.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

#include "maintbot/experiments/campaign.hpp"

namespace maintbot::cli {

enum class ProgressMode { kBar, kLines, kJson, kNone };

// "auto" (a bar when `err_is_tty`, else lines), "bar", "lines", "json" or "none"; throws
// InputError otherwise.
[[nodiscard]] ProgressMode parse_progress_mode(std::string_view name, bool err_is_tty);

// The campaign's on_trial callback for the mode, writing to `err` (null for kNone).
[[nodiscard]] std::function<void(const experiments::TrialDone&)> progress_printer(
    ProgressMode mode, std::ostream& err);

// "3 m 12 s", "45 s", "1 h 02 m": an estimate, to the second below a minute.
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace maintbot::cli
