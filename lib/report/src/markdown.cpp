#include <cmath>
#include <cstdio>

#include "spinstrike/io.hpp"
#include "spinstrike/report.hpp"

namespace spinstrike::report {

std::string Fixed(double value, int decimals) {
  if (std::isnan(value)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string MaeSd(double mae, double sd, int n, int decimals) {
  if (n == 0) return "—";
  return Fixed(mae, decimals) + " ± " + Fixed(sd, decimals) + " (" + std::to_string(n) + ")";
}

void Markdown::Heading(int level, const std::string& text) {
  if (!text_.empty()) text_ += '\n';
  text_ += std::string(static_cast<size_t>(std::max(1, std::min(level, 6))), '#') + " " + text + "\n";
}

void Markdown::Paragraph(const std::string& text) { text_ += "\n" + text + "\n"; }

void Markdown::Bullets(const std::vector<std::string>& items) {
  text_ += '\n';
  for (const auto& item : items) text_ += "- " + item + "\n";
}

void Markdown::Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  auto cell = [](std::string s) {
    for (size_t p = s.find('|'); p != std::string::npos; p = s.find('|', p + 2)) s.replace(p, 1, "\\|");
    return s;
  };
  text_ += "\n|";
  for (const auto& h : header) text_ += " " + cell(h) + " |";
  text_ += "\n|";
  for (size_t i = 0; i < header.size(); ++i) text_ += "---|";
  text_ += "\n";
  for (const auto& row : rows) {
    text_ += "|";
    for (size_t i = 0; i < header.size(); ++i) text_ += " " + (i < row.size() ? cell(row[i]) : std::string()) + " |";
    text_ += "\n";
  }
}

void Markdown::Image(const std::string& relative_path, const std::string& alt) {
  text_ += "\n![" + alt + "](" + relative_path + ")\n";
}

void Markdown::Code(const std::string& text) { text_ += "\n```\n" + text + (text.empty() || text.back() != '\n' ? "\n" : "") + "```\n"; }

Status Markdown::Write(const std::string& path) const { return WriteFileAtomically(path, text_); }

}  // namespace spinstrike::report
