#include <lumis/core/io/detail/calibration_node.hpp>

#include <algorithm>
#include <utility>

namespace lumis {
namespace {

const std::string& emptyString()
{
    static const std::string empty;
    return empty;
}

} // namespace

const CalibrationNode& CalibrationNode::none()
{
    static const CalibrationNode shared;
    return shared;
}

CalibrationNode CalibrationNode::map(int line)
{
    CalibrationNode n;
    n.kind_ = Kind::Map;
    n.line_ = line;
    return n;
}

CalibrationNode CalibrationNode::sequence(int line)
{
    CalibrationNode n;
    n.kind_ = Kind::Sequence;
    n.line_ = line;
    return n;
}

CalibrationNode CalibrationNode::integer(std::int64_t value, int line)
{
    CalibrationNode n;
    n.kind_ = Kind::Integer;
    n.integer_ = value;
    n.line_ = line;
    return n;
}

CalibrationNode CalibrationNode::real(double value, int line)
{
    CalibrationNode n;
    n.kind_ = Kind::Real;
    n.real_ = value;
    n.line_ = line;
    return n;
}

CalibrationNode CalibrationNode::string(std::string value, int line)
{
    CalibrationNode n;
    n.kind_ = Kind::String;
    n.text_ = std::move(value);
    n.line_ = line;
    return n;
}

const CalibrationNode& CalibrationNode::operator[](std::string_view key) const
{
    if (kind_ != Kind::Map)
        return none();
    if (!index_.empty()) {
        const auto indexed = index_.find(std::string(key));
        return indexed == index_.end() ? none() : children_[indexed->second];
    }
    const auto found = std::find(keys_.begin(), keys_.end(), key);
    return found == keys_.end() ? none() : children_[static_cast<std::size_t>(found - keys_.begin())];
}

const CalibrationNode& CalibrationNode::operator[](std::size_t index) const
{
    return index < children_.size() ? children_[index] : none();
}

const std::string& CalibrationNode::keyAt(std::size_t index) const
{
    return index < keys_.size() ? keys_[index] : emptyString();
}

double CalibrationNode::real() const
{
    if (kind_ == Kind::Integer)
        return static_cast<double>(integer_);
    return kind_ == Kind::Real ? real_ : 0.0;
}

const std::string& CalibrationNode::string() const { return kind_ == Kind::String ? text_ : emptyString(); }

std::string_view CalibrationNode::kindName() const
{
    switch (kind_) {
    case Kind::Map:
        return "a map";
    case Kind::Sequence:
        return "a sequence";
    case Kind::Integer:
    case Kind::Real:
        return "a number";
    case Kind::String:
        return "a string";
    case Kind::None:
        break;
    }
    return "nothing";
}

CalibrationNode& CalibrationNode::append(CalibrationNode item)
{
    children_.push_back(std::move(item));
    return children_.back();
}

CalibrationNode* CalibrationNode::insert(std::string key, CalibrationNode value)
{
    if (index_.empty() && keys_.size() >= kIndexedFrom)
        for (std::size_t i = 0; i < keys_.size(); ++i)
            index_.emplace(keys_[i], i);
    if (!index_.empty() ? !index_.emplace(key, keys_.size()).second
                        : std::find(keys_.begin(), keys_.end(), key) != keys_.end())
        return nullptr;
    keys_.push_back(std::move(key));
    children_.push_back(std::move(value));
    return &children_.back();
}

} // namespace lumis
