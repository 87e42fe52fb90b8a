// A viewer script (docs/viewer.md, "Scripted mode"): its lines read once, handed out a command at
// a time, and the waits between them (frames, a file to appear). What each command does is the
// App's (App::scriptStep in script.cpp): this part knows the lines, not the viewer.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace shadelab::view {

class Script {
public:
    struct Command {
        std::string name, rest;  ///< "set" and "lights.0.position=[1,2,3]"; rest trimmed
        std::size_t line = 0;    ///< 1-based
    };

    /// Reads the file; false when it cannot be read.
    bool read(const std::string& path);
    /// A script was given (its commands may have ended).
    bool given() const { return !lines_.empty(); }
    /// The next command, or none at the end. Blank lines and comments ('#' to the end of the
    /// line, but not within `set`'s JSON) are skipped.
    std::optional<Command> next();
    /// The command just taken is taken again by the next call (a wait-for whose file is not yet there).
    void again() { --at_; }
    /// The rest is skipped (quit).
    void end() { at_ = lines_.size(); }
    /// Throws InputError "SCRIPT:LINE: COMMAND: why".
    [[noreturn]] void fail(const Command& c, const std::string& why) const;

    /// `wait N`: N frames pass before the next command; waiting() counts one down.
    void waitFrames(int n) { frames_ = n; }
    bool waiting() {
        if (frames_ <= 0) return false;
        --frames_;
        return true;
    }
    bool framesLeft() const { return frames_ > 0; }
    /// `wait-for PATH`: whether the file is there; after 20 s without it, fails the command.
    bool fileAppeared(const Command& c, const std::string& path);
    /// Whether `ready`; a command that waits for it fails after `seconds` without it, saying `why`.
    bool until(const Command& c, bool ready, int seconds, const std::string& why);

private:
    std::string path_;
    std::vector<std::string> lines_;
    std::size_t at_ = 0;
    int frames_ = 0;
    std::chrono::steady_clock::time_point waitingSince_{};
};

}  // namespace shadelab::view
