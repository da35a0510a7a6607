#pragma once
// A temporary folder per test, removed afterwards.

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace inkplay::test {

class TempDir {
public:
    TempDir()
    {
        std::random_device rd;
        m_path = std::filesystem::temp_directory_path() / ("inkplay-test-" + std::to_string(rd()));
        std::filesystem::create_directories(m_path);
    }
    ~TempDir() { std::filesystem::remove_all(m_path); }
    std::string operator/(const std::string& name) const { return (m_path / name).string(); }
    std::string str() const { return m_path.string(); }
    std::string write(const std::string& name, const std::string& text) const
    {
        std::ofstream(m_path / name) << text;
        return *this / name;
    }

private:
    std::filesystem::path m_path;
};

}  // namespace inkplay::test
