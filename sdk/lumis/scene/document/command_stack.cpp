// Undo and redo: a step is what one undo takes back — one command, or every command of a
// gesture (with consecutive same-key commands merged into one).
#include <lumis/scene/document/commands.hpp>

#include <typeinfo>

namespace lumis {

struct CommandStack::Step {
    std::vector<std::unique_ptr<Command>> commands;
};

CommandStack::CommandStack(SceneDocument& document, std::size_t max_steps) : doc_(document), max_steps_(std::max<std::size_t>(max_steps, 1)) {}
CommandStack::~CommandStack() = default;

void CommandStack::execute(std::unique_ptr<Command> command)
{
    doc_.apply(*command); // refused: throws, nothing recorded
    if (gesture_depth_ > 0 && gesture_open_) {
        // The gesture's step is the last done one (undo closes a gesture, so nothing follows it).
        if (clean_ == done_)
            clean_.reset(); // the saved state was inside this step
        std::vector<std::unique_ptr<Command>>& commands = steps_[done_ - 1]->commands;
        Command& last = *commands.back();
        const std::string key = command->mergeKey();
        if (!key.empty() && key == last.mergeKey() && typeid(last) == typeid(*command))
            last.mergeWith(*command);
        else
            commands.push_back(std::move(command));
        return;
    }
    steps_.resize(done_); // what could be redone is gone
    if (clean_ && *clean_ > done_)
        clean_.reset();
    auto step = std::make_unique<Step>();
    step->commands.push_back(std::move(command));
    steps_.push_back(std::move(step));
    ++done_;
    gesture_open_ = gesture_depth_ > 0;
    if (steps_.size() > max_steps_) {
        steps_.erase(steps_.begin());
        --done_;
        if (clean_)
            clean_ = *clean_ == 0 ? std::optional<std::size_t>() : std::optional<std::size_t>(*clean_ - 1);
    }
}

void CommandStack::undo()
{
    gesture_depth_ = 0;
    gesture_open_ = false;
    if (done_ == 0)
        return;
    Step& step = *steps_[done_ - 1];
    for (auto it = step.commands.rbegin(); it != step.commands.rend(); ++it)
        doc_.revert(**it);
    --done_;
}

void CommandStack::redo()
{
    if (done_ == steps_.size())
        return;
    for (const std::unique_ptr<Command>& command : steps_[done_]->commands)
        doc_.apply(*command);
    ++done_;
}

bool CommandStack::canUndo() const { return done_ > 0; }
bool CommandStack::canRedo() const { return done_ < steps_.size(); }
std::string CommandStack::undoLabel() const { return canUndo() ? steps_[done_ - 1]->commands.front()->label() : std::string(); }
std::string CommandStack::redoLabel() const { return canRedo() ? steps_[done_]->commands.front()->label() : std::string(); }

void CommandStack::beginGesture()
{
    if (gesture_depth_++ == 0)
        gesture_open_ = false; // the gesture's first command starts its step
}

void CommandStack::endGesture()
{
    if (gesture_depth_ > 0 && --gesture_depth_ == 0)
        gesture_open_ = false;
}

void CommandStack::markClean() { clean_ = done_; }
bool CommandStack::isClean() const { return clean_ == done_; }

void CommandStack::clear()
{
    const bool clean = isClean();
    steps_.clear();
    done_ = 0;
    clean_ = clean ? std::optional<std::size_t>(0) : std::nullopt;
    gesture_depth_ = 0;
    gesture_open_ = false;
}

} // namespace lumis
