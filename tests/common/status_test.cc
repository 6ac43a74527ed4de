#include "common/status.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace truav {
namespace {

StatusOr<int> Parse(const std::string& s) {
  if (s.empty()) return Status::InvalidArgument("{}: empty", "field");
  if (s == "missing") return Status::NotFound("{} not found", s);
  return static_cast<int>(s.size());
}

Status Twice(const std::string& s, int* out) {
  ASSIGN_OR_RETURN(const int n, Parse(s));
  *out = 2 * n;
  return Status::Ok();
}

Status Chain(const std::string& a, const std::string& b, int* calls) {
  ++*calls;
  int ignored = 0;
  RETURN_IF_ERROR(Twice(a, &ignored));
  ++*calls;
  RETURN_IF_ERROR(Parse(b));  // a StatusOr works too
  ++*calls;
  return Status::Ok();
}

StatusOr<std::unique_ptr<int>> MoveOnly(bool ok) {
  if (!ok) return Status::Unavailable("no value");
  return std::make_unique<int>(7);
}

StatusOr<int> UseMoveOnly(bool ok) {
  ASSIGN_OR_RETURN(std::unique_ptr<int> p, MoveOnly(ok));
  return *p + 1;
}

TEST(Status, CodesAndFormattedMessages) {
  const Status s = Status::InvalidArgument("{}: learn.gamma must be in (0, 1] (got {})", "c.pbtxt", 1.5);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "c.pbtxt: learn.gamma must be in (0, 1] (got 1.5)");
  EXPECT_EQ(s.ToString(), "invalid argument: c.pbtxt: learn.gamma must be in (0, 1] (got 1.5)");
  EXPECT_EQ(Status::Corruption("x").code(), StatusCode::kCorruption);
  EXPECT_EQ(Status::NotFound("x").code(), StatusCode::kNotFound);
  EXPECT_EQ(Status::Unavailable("x").code(), StatusCode::kUnavailable);
  EXPECT_EQ(Status::Internal("x").code(), StatusCode::kInternal);
  EXPECT_TRUE(Status::Ok().ok());
  EXPECT_EQ(Status::Ok().ToString(), "ok");
  EXPECT_EQ(StatusCodeName(StatusCode::kNotFound), "not found");
}

TEST(Status, WithPrefixKeepsTheCode) {
  const Status s = Status::Corruption("checksum mismatch").WithPrefix("run/checkpoint.bin");
  EXPECT_EQ(s.code(), StatusCode::kCorruption);
  EXPECT_EQ(s.message(), "run/checkpoint.bin: checksum mismatch");
  EXPECT_TRUE(Status::Ok().WithPrefix("anything").ok());
}

TEST(Status, AssignOrReturnPassesTheValueOrTheError) {
  int out = 0;
  EXPECT_TRUE(Twice("abc", &out).ok());
  EXPECT_EQ(out, 6);
  const Status e = Twice("", &out);
  EXPECT_EQ(e.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(e.message(), "field: empty");
  EXPECT_EQ(out, 6);  // untouched on error
  EXPECT_EQ(UseMoveOnly(true).value(), 8);
  EXPECT_EQ(UseMoveOnly(false).code(), StatusCode::kUnavailable);
}

TEST(Status, ReturnIfErrorStopsAtTheFirstError) {
  int calls = 0;
  EXPECT_TRUE(Chain("a", "b", &calls).ok());
  EXPECT_EQ(calls, 3);
  calls = 0;
  EXPECT_EQ(Chain("", "b", &calls).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(calls, 1);
  calls = 0;
  const Status s = Chain("a", "missing", &calls);
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "missing not found");
  EXPECT_EQ(calls, 2);
}

TEST(Status, AStatusOrFromAnOkStatusIsAnInternalError) {
  const StatusOr<int> v{Status::Ok()};
  EXPECT_FALSE(v.ok());
  EXPECT_EQ(v.code(), StatusCode::kInternal);
}

}  // namespace
}  // namespace truav
