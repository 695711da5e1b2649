// The GPIO button and LED drivers against fake GPIO lines: debouncing, long press, patterns.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "drivers/fake/fake_gpio.h"
#include "drivers/fake/recording_led.h"
#include "drivers/fake/scripted_button.h"
#include "drivers/gpio/button_debouncer.h"
#include "drivers/gpio/gpio_button.h"
#include "drivers/gpio/gpio_led.h"
#include "drivers/log.h"

namespace rig::drivers {
namespace {

constexpr int64_t kMs = 1000000;
constexpr int64_t kStart = 1000000000;

std::vector<ButtonEvent> drain(Button& button, int timeoutMs = 5000) {
  std::vector<ButtonEvent> events;
  ButtonEvent event;
  while (button.waitEvent(event, timeoutMs) == 0) events.push_back(event);
  return events;
}

TEST(ButtonDebouncer, BouncingPressIsOnePressStampedAtTheFirstEdge) {
  ButtonDebouncer debouncer({20 * kMs, 1500 * kMs});
  debouncer.reset(false, 0);
  std::vector<ButtonEvent> out;
  // 5 ms of chatter, ending pressed.
  for (int i = 0; i <= 10; ++i) debouncer.edge(i % 2 == 0, 100 * kMs + i * kMs / 2, out);
  debouncer.advance(110 * kMs, out);
  EXPECT_TRUE(out.empty()) << "must wait for the line to settle";
  debouncer.advance(125 * kMs + kMs / 2, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, ButtonEvent::Kind::Press);
  EXPECT_EQ(out[0].timestampNs, 100 * kMs);
}

TEST(ButtonDebouncer, EdgesThatEndWhereTheyStartedAreAGlitch) {
  ButtonDebouncer debouncer;
  debouncer.reset(false, 0);
  std::vector<ButtonEvent> out;
  debouncer.edge(true, 10 * kMs, out);
  debouncer.edge(false, 12 * kMs, out);
  debouncer.advance(100 * kMs, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(debouncer.nextDeadlineNs(), -1);
}

TEST(ButtonDebouncer, ReleaseBeforeTheLongPressTimeIsNoLongPressEvenIfSettledLater) {
  ButtonDebouncer debouncer({20 * kMs, 1000 * kMs});
  debouncer.reset(false, 0);
  std::vector<ButtonEvent> out;
  debouncer.edge(true, 0, out);
  debouncer.advance(30 * kMs, out);
  debouncer.edge(false, 995 * kMs, out);  // released 5 ms before the long-press moment
  debouncer.advance(1005 * kMs, out);     // past 1 s, but the release has not settled yet
  debouncer.advance(2000 * kMs, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].kind, ButtonEvent::Kind::Release);
  EXPECT_EQ(out[1].timestampNs, 995 * kMs);
}

TEST(GpioButton, FiveMillisecondBounceGivesExactlyOnePressAndOneRelease) {
  FakeClock clock(kStart);
  ButtonScript script;
  script.press(kStart + 100 * kMs, 300 * kMs, 5 * kMs);
  ASSERT_GT(script.edges().size(), 10u) << "the script must really bounce";
  ScriptedButton button(clock, script);
  ASSERT_EQ(button.open(), 0);
  const auto events = drain(button, 3000);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, ButtonEvent::Kind::Press);
  EXPECT_EQ(events[0].timestampNs, kStart + 100 * kMs);
  EXPECT_EQ(events[1].kind, ButtonEvent::Kind::Release);
  EXPECT_EQ(events[1].timestampNs, kStart + 400 * kMs);
}

TEST(GpioButton, LongPressIsReportedOnceWhileHeld) {
  FakeClock clock(kStart);
  ButtonScript script;
  script.press(kStart + 50 * kMs, 4000 * kMs, 3 * kMs);
  ScriptedButton button(clock, script, {20 * kMs, 1500 * kMs});
  ASSERT_EQ(button.open(), 0);
  ButtonEvent event;
  ASSERT_EQ(button.waitEvent(event, 1000), 0);
  EXPECT_EQ(event.kind, ButtonEvent::Kind::Press);
  ASSERT_EQ(button.waitEvent(event, 5000), 0);
  EXPECT_EQ(event.kind, ButtonEvent::Kind::LongPress);
  EXPECT_EQ(event.timestampNs, kStart + 1550 * kMs);
  // Reported when it happened, not when the button was let go.
  EXPECT_LT(clock.nowNs(), kStart + 4050 * kMs);
  ASSERT_EQ(button.waitEvent(event, 5000), 0);
  EXPECT_EQ(event.kind, ButtonEvent::Kind::Release);
  EXPECT_EQ(button.waitEvent(event, 5000), -EAGAIN);
}

TEST(GpioButton, ShortPressesAndNoiseSpikes) {
  FakeClock clock(kStart);
  ButtonScript script;
  script.press(kStart + 10 * kMs, 120 * kMs, 4 * kMs)
      .glitch(kStart + 500 * kMs, 2 * kMs)
      .press(kStart + 800 * kMs, 200 * kMs, 2 * kMs);
  ScriptedButton button(clock, script);
  ASSERT_EQ(button.open(), 0);
  const auto events = drain(button, 3000);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, ButtonEvent::Kind::Press);
  EXPECT_EQ(events[2].kind, ButtonEvent::Kind::Press);
  EXPECT_EQ(events[2].timestampNs, kStart + 800 * kMs);
  for (const auto& e : events) EXPECT_NE(e.kind, ButtonEvent::Kind::LongPress);
}

TEST(GpioButton, TimesOutWithoutEdgesAndReportsALineFailure) {
  FakeClock clock(kStart);
  ScriptedButton button(clock, ButtonScript{});
  ASSERT_EQ(button.open(), 0);
  ButtonEvent event;
  EXPECT_EQ(button.waitEvent(event, 250), -EAGAIN);
  EXPECT_EQ(clock.nowNs(), kStart + 250 * kMs);
  std::vector<std::string> messages;
  const LogSink previous =
      setLogSink([&](LogLevel, const std::string& message) { messages.push_back(message); });
  button.line().failFrom(kStart + 300 * kMs, -ENODEV);
  EXPECT_EQ(button.waitEvent(event, 1000), -ENODEV);
  setLogSink(previous);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("fake-gpio:0"), std::string::npos) << messages[0];
}

TEST(LedPattern, BlinkTiming) {
  const LedPattern blink = LedPattern::blink(100, 30);
  EXPECT_TRUE(ledLitAt(blink, 0));
  EXPECT_TRUE(ledLitAt(blink, 29));
  EXPECT_FALSE(ledLitAt(blink, 30));
  EXPECT_TRUE(ledLitAt(blink, 100));
  EXPECT_EQ(ledNextChangeNs(blink, 0), 30);
  EXPECT_EQ(ledNextChangeNs(blink, 30), 100);
  EXPECT_EQ(ledNextChangeNs(blink, 250), 300);
  EXPECT_EQ(ledNextChangeNs(LedPattern::on(), 5), -1);
  EXPECT_FALSE(ledLitAt(LedPattern::off(), 5));
}

TEST(RecordingLed, TimelineGivesTheLevelAtAnyTime) {
  FakeClock clock(kStart);
  RecordingLed led(clock);
  ASSERT_EQ(led.open(), 0);
  ASSERT_EQ(led.setPattern(LedPattern::on()), 0);
  clock.advanceNs(500 * kMs);
  ASSERT_EQ(led.setPattern(LedPattern::fastBlink()), 0);
  EXPECT_TRUE(led.litAt(kStart + 100 * kMs));
  EXPECT_TRUE(led.litAt(kStart + 500 * kMs + 100 * kMs));
  EXPECT_FALSE(led.litAt(kStart + 500 * kMs + 200 * kMs));
  EXPECT_EQ(led.patternAt(kStart + 10 * kMs), LedPattern::on());
  EXPECT_EQ(led.timeline().size(), 2u);
}

// Waits (bounded) until the fake line reaches `value`: a synchronisation, not a timing check.
bool waitForValue(const FakeGpioOutputLine& line, int value) {
  for (int i = 0; i < 2000; ++i) {
    if (line.value() == value) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(GpioLed, DrivesTheLineFromItsTimerThread) {
  auto owned = std::make_unique<FakeGpioOutputLine>();
  FakeGpioOutputLine& line = *owned;
  GpioLed led(std::move(owned));
  EXPECT_EQ(led.setPattern(LedPattern::on()), -EBADF) << "not open yet";
  ASSERT_EQ(led.open(), 0);
  ASSERT_EQ(led.setPattern(LedPattern::on()), 0);
  EXPECT_TRUE(waitForValue(line, 1));
  // A blink toggles the line by itself.
  ASSERT_EQ(led.setPattern(LedPattern::blink(4 * kMs, 2 * kMs)), 0);
  size_t writes = 0;
  for (int i = 0; i < 2000 && writes < 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    writes = line.writes().size();
  }
  EXPECT_GE(writes, 6u);
  ASSERT_EQ(led.setPattern(LedPattern::off()), 0);
  EXPECT_TRUE(waitForValue(line, 0));
  led.close();
  EXPECT_FALSE(line.requested());
  const auto all = line.writes();
  for (size_t i = 1; i < all.size(); ++i) EXPECT_NE(all[i].value, all[i - 1].value);
}

TEST(GpioLed, OpenFailsCleanlyWhenTheLineCannotBeRequested) {
  auto owned = std::make_unique<FakeGpioOutputLine>();
  owned->failWith(-EBUSY);
  GpioLed led(std::move(owned));
  const LogSink previous = setLogSink([](LogLevel, const std::string&) {});
  EXPECT_EQ(led.open(), -EBUSY);
  setLogSink(previous);
}

}  // namespace
}  // namespace rig::drivers

namespace rig::drivers {
namespace {

// On the box: RIG_TEST_GPIO_BUTTON=gpiochip0:17 names the button line (active low).
TEST(RealGpioButton, OpensTheConfiguredLine) {
  const char* line = std::getenv("RIG_TEST_GPIO_BUTTON");
  if (!line) GTEST_SKIP() << "set RIG_TEST_GPIO_BUTTON=CHIP:OFFSET to test a real button line";
  const std::string text = line;
  const size_t colon = text.rfind(':');
  ASSERT_NE(colon, std::string::npos) << "RIG_TEST_GPIO_BUTTON must be CHIP:OFFSET";
  GpioButton button(
      makeGpiodInputLine(text.substr(0, colon), unsigned(std::stoul(text.substr(colon + 1)))),
      true);
  ASSERT_EQ(button.open(), 0);
  ButtonEvent event;
  const int status = button.waitEvent(event, 10);
  EXPECT_TRUE(status == 0 || status == -EAGAIN) << status;
}

}  // namespace
}  // namespace rig::drivers
