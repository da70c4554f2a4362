#pragma once
// The scenarios omni-view offers to run: the shipped ones and any file the user gave, with the one
// that runs selected, so that the list always shows what runs.

#include <string>
#include <vector>

namespace omni::view {

/// One scenario the view offers: what the list shows and the file it runs.
struct ScenarioChoice {
  std::string label;
  std::string path;
};

class ScenarioList {
 public:
  /// The shipped scenarios, by name (config::shipped_scenarios()), each at shipped_dir/<name>.yaml;
  /// none selected.
  ScenarioList(const std::vector<std::string>& shipped, const std::string& shipped_dir);

  /// Selects the scenario file at path (as config::resolve_scenario_path gives it). A file that is
  /// none of the list's (compared as canonical paths) is added first, under label; a shipped one
  /// keeps its name. @returns the index of the selected choice.
  int select_file(const std::string& path, const std::string& label);
  /// Selects choice index (what the user picked); an index outside the list selects none.
  void select(int index) noexcept;

  [[nodiscard]] const std::vector<ScenarioChoice>& choices() const noexcept { return choices_; }
  /// The index of the selected choice; -1 for none.
  [[nodiscard]] int selected() const noexcept { return selected_; }
  /// The selected choice; nullptr for none.
  [[nodiscard]] const ScenarioChoice* selected_choice() const noexcept;

 private:
  std::vector<ScenarioChoice> choices_;
  int selected_ = -1;
};

}  // namespace omni::view
