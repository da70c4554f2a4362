#include "omni/view/scenario_list.hpp"

#include <filesystem>
#include <system_error>

namespace omni::view {
namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  const auto ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) {
    return a == b;
  }
  const auto cb = std::filesystem::weakly_canonical(b, ec);
  return ec ? a == b : ca == cb;
}

}  // namespace

ScenarioList::ScenarioList(const std::vector<std::string>& shipped, const std::string& shipped_dir) {
  choices_.reserve(shipped.size() + 1);
  for (const std::string& name : shipped) {
    choices_.push_back({name, shipped_dir + "/" + name + ".yaml"});
  }
}

int ScenarioList::select_file(const std::string& path, const std::string& label) {
  for (std::size_t i = 0; i < choices_.size(); ++i) {
    if (same_file(choices_[i].path, path)) {
      selected_ = static_cast<int>(i);
      return selected_;
    }
  }
  choices_.insert(choices_.begin(), {label, path});
  selected_ = 0;
  return selected_;
}

void ScenarioList::select(int index) noexcept {
  selected_ = index >= 0 && static_cast<std::size_t>(index) < choices_.size() ? index : -1;
}

const ScenarioChoice* ScenarioList::selected_choice() const noexcept {
  return selected_ < 0 ? nullptr : &choices_[static_cast<std::size_t>(selected_)];
}

}  // namespace omni::view
