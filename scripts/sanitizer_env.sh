# Sourced by test_sanitizers.sh and test_fuzz.sh: every sanitizer report is fatal.
# halt_on_error stops at the first report and abort_on_error makes it an abort (a crash to
# ctest and to libFuzzer alike); the build's -fno-sanitize-recover=all does the same for UBSan.
# detect_leaks: LeakSanitizer runs at exit, on our allocations and the libraries'.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
