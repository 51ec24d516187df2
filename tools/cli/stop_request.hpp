// SIGINT and SIGTERM as a request to stop at the next safe point: a run writes its checkpoint
// and exits 130, a sweep passes the request on to its running cases.
#pragma once

#include <csignal>

namespace interphase::cli {

namespace detail {
inline volatile std::sig_atomic_t stop_flag = 0;
extern "C" inline void raise_stop_flag(int) { stop_flag = 1; }
}  // namespace detail

/// Catches SIGINT and SIGTERM while it lives and puts the previous handlers back after.
class StopRequest {
 public:
  StopRequest()
      : int_(std::signal(SIGINT, detail::raise_stop_flag)), term_(std::signal(SIGTERM, detail::raise_stop_flag)) {
    detail::stop_flag = 0;
  }
  StopRequest(const StopRequest&) = delete;
  StopRequest& operator=(const StopRequest&) = delete;
  ~StopRequest() {
    std::signal(SIGINT, int_);
    std::signal(SIGTERM, term_);
  }

  [[nodiscard]] bool requested() const noexcept { return detail::stop_flag != 0; }

 private:
  void (*int_)(int);
  void (*term_)(int);
};

}  // namespace interphase::cli
