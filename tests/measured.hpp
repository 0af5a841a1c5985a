// What a test measured, for the reader of a failure: kept while the test runs and printed
// only when it fails, so that a passing suite stays quiet. The same lines go to the XML
// report (--gtest_output=xml) as the test's properties measured_1, measured_2, ..., failed
// or not.
#ifndef OMNIPARA_TESTS_MEASURED_HPP
#define OMNIPARA_TESTS_MEASURED_HPP

#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace omnipara_test {

namespace measured_detail {

inline std::vector<std::string>& lines()
{
    static std::vector<std::string> kept;
    return kept;
}

class PrintWhenFailed : public ::testing::EmptyTestEventListener
{
    void OnTestStart(const ::testing::TestInfo&) override { lines().clear(); }

    void OnTestEnd(const ::testing::TestInfo& test) override
    {
        if (test.result()->Failed())
            for (const std::string& line : lines())
                std::printf("[ measured ] %s\n", line.c_str());
        lines().clear();
    }
};

// Registered once per program, before main, whichever test file includes this header first.
inline const bool kRegistered =
        (::testing::UnitTest::GetInstance()->listeners().Append(new PrintWhenFailed), true);

}  // namespace measured_detail

/// Keeps one line of what the running test measured (printf's format, checked by the compiler).
inline void measured(const char* format, ...) __attribute__((format(printf, 1, 2)));

inline void measured(const char* format, ...)
{
    va_list args, copy;
    va_start(args, format);
    va_copy(copy, args);
    std::string line(static_cast<size_t>(std::vsnprintf(nullptr, 0, format, copy)), '\0');
    va_end(copy);
    std::vsnprintf(&line[0], line.size() + 1, format, args);
    va_end(args);
    measured_detail::lines().push_back(line);
    // One key a line: a property given twice keeps only its last value.
    ::testing::Test::RecordProperty("measured_" + std::to_string(measured_detail::lines().size()),
                                    line);
}

}  // namespace omnipara_test

#endif  // OMNIPARA_TESTS_MEASURED_HPP
