// BVH reader, skeleton forward kinematics and the default mapping of human joint names.

#include "marionette/bvh.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace marionette {

int BvhMotion::findJoint(std::string_view name) const
{
    for (std::size_t j = 0; j < joints.size(); ++j)
        if (joints[j].name == name)
            return int(j);
    return -1;
}

namespace {

// whitespace-separated tokens with the line each starts on
struct Token {
    std::string text;
    int line = 0;
};

std::vector<Token> tokenize(std::string_view text)
{
    std::vector<Token> tokens;
    int line = 1;
    std::size_t i = 0;
    while (i < text.size()) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
        } else {
            const std::size_t start = i;
            while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])))
                ++i;
            tokens.push_back({std::string(text.substr(start, i - start)), line});
        }
    }
    return tokens;
}

bool parseDouble(const std::string& token, double& value)
{
    char* end = nullptr;
    value = std::strtod(token.c_str(), &end);
    return !token.empty() && end == token.c_str() + token.size() && std::isfinite(value);
}

std::string lowercase(std::string_view text)
{
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return out;
}

class Parser {
public:
    Parser(std::vector<Token> tokens, std::string file) : m_tokens(std::move(tokens)), m_file(std::move(file)) {}

    Result<BvhMotion> run()
    {
        if (!expect("HIERARCHY"))
            return m_error;
        while (peek() == "ROOT")
            if (!joint(-1))
                return m_error;
        if (m_motion.joints.empty())
            return fail("expected ROOT");
        if (!expect("MOTION") || !expect("Frames:"))
            return m_error;
        double frames = 0;
        if (!number(frames) || frames < 1 || frames != std::floor(frames) || frames > 1e7)
            return fail("'Frames:' needs a positive whole number");
        if (!expect("Frame") || !expect("Time:"))
            return m_error;
        if (!number(m_motion.frameTime) || !(m_motion.frameTime > 0.0))
            return fail("'Frame Time:' needs a positive number of seconds");
        m_motion.frames.resize(m_channels, Eigen::Index(frames));
        for (Eigen::Index f = 0; f < m_motion.frames.cols(); ++f)
            for (Eigen::Index c = 0; c < m_channels; ++c) {
                if (m_next >= m_tokens.size())
                    return fail("the file ends in frame " + std::to_string(f + 1) + " of " + std::to_string(m_motion.frames.cols()));
                if (!number(m_motion.frames(c, f)))
                    return m_error;
            }
        if (m_next < m_tokens.size())
            return fail("more values than " + std::to_string(m_motion.frames.cols()) + " frames of " + std::to_string(m_channels) + " channels");
        return std::move(m_motion);
    }

private:
    std::string peek() const { return m_next < m_tokens.size() ? m_tokens[m_next].text : std::string(); }

    Error fail(const std::string& reason)
    {
        const int line = m_next < m_tokens.size() ? m_tokens[m_next].line : (m_tokens.empty() ? 1 : m_tokens.back().line);
        m_error = Error{m_file, "line " + std::to_string(line), reason};
        return m_error;
    }

    bool expect(const std::string& word)
    {
        if (peek() != word) {
            fail("expected '" + word + "'" + (m_next < m_tokens.size() ? ", found '" + peek() + "'" : std::string(", found the end of the file")));
            return false;
        }
        ++m_next;
        return true;
    }

    bool number(double& value)
    {
        if (m_next >= m_tokens.size() || !parseDouble(m_tokens[m_next].text, value)) {
            fail(m_next < m_tokens.size() ? "'" + peek() + "' is not a finite number" : "expected a number, found the end of the file");
            return false;
        }
        ++m_next;
        return true;
    }

    // ROOT|JOINT name { OFFSET x y z CHANNELS n ... (JOINT ...| End Site { OFFSET x y z })* }
    bool joint(int parent)
    {
        if (++m_depth > 256) {
            fail("the hierarchy nests deeper than 256 joints");
            return false;
        }
        ++m_next; // ROOT or JOINT
        if (m_next >= m_tokens.size() || peek() == "{") {
            fail("a joint needs a name");
            return false;
        }
        BvhJoint joint;
        joint.name = m_tokens[m_next++].text;
        joint.parent = parent;
        if (m_motion.findJoint(joint.name) >= 0) {
            --m_next;
            fail("joint '" + joint.name + "' appears twice");
            return false;
        }
        if (!expect("{") || !expect("OFFSET") || !number(joint.offset.x()) || !number(joint.offset.y()) || !number(joint.offset.z()))
            return false;
        if (!expect("CHANNELS"))
            return false;
        double count = 0;
        if (!number(count) || count < 0 || count > 6 || count != std::floor(count)) {
            fail("CHANNELS needs a count from 0 to 6");
            return false;
        }
        for (int c = 0; c < int(count); ++c) {
            static const std::vector<std::pair<std::string, BvhChannel>> names = {
                {"xposition", BvhChannel::Xposition}, {"yposition", BvhChannel::Yposition}, {"zposition", BvhChannel::Zposition},
                {"xrotation", BvhChannel::Xrotation}, {"yrotation", BvhChannel::Yrotation}, {"zrotation", BvhChannel::Zrotation}};
            const std::string name = lowercase(peek());
            const auto found = std::find_if(names.begin(), names.end(), [&](const auto& entry) { return entry.first == name; });
            if (found == names.end()) {
                fail("unknown channel '" + peek() + "'");
                return false;
            }
            joint.channels.push_back(found->second);
            ++m_next;
        }
        joint.firstChannel = int(m_channels);
        m_channels += Eigen::Index(joint.channels.size());
        const int index = int(m_motion.joints.size());
        const std::string name = joint.name;
        m_motion.joints.push_back(std::move(joint));
        while (true) {
            const std::string word = peek();
            if (word == "JOINT") {
                if (!this->joint(index))
                    return false;
            } else if (word == "End") {
                ++m_next;
                BvhJoint end;
                end.name = name + "_end";
                end.parent = index;
                end.endSite = true;
                end.firstChannel = int(m_channels);
                if (!expect("Site") || !expect("{") || !expect("OFFSET") || !number(end.offset.x()) || !number(end.offset.y()) ||
                    !number(end.offset.z()) || !expect("}"))
                    return false;
                m_motion.joints.push_back(std::move(end));
            } else if (word == "}") {
                ++m_next;
                --m_depth;
                return true;
            } else {
                fail(word.empty() ? "the hierarchy ends before joint '" + name + "' is closed" : "expected JOINT, End Site or '}', found '" + word + "'");
                return false;
            }
        }
    }

    std::vector<Token> m_tokens;
    std::string m_file;
    std::size_t m_next = 0;
    int m_depth = 0;
    Eigen::Index m_channels = 0;
    BvhMotion m_motion;
    Error m_error;
};

} // namespace

Result<BvhMotion> parseBvh(std::string_view text, const std::string& file)
{
    return Parser(tokenize(text), file).run();
}

Result<BvhMotion> readBvhFile(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path, "", "cannot open the file"};
    std::ostringstream text;
    text << in.rdbuf();
    return parseBvh(text.str(), path);
}

std::vector<Eigen::Isometry3d> bvhForwardKinematics(const BvhMotion& motion, int frame)
{
    std::vector<Eigen::Isometry3d> world(motion.joints.size(), Eigen::Isometry3d::Identity());
    const auto values = motion.frames.col(frame);
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        const BvhJoint& joint = motion.joints[j];
        Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
        local.translation() = joint.offset;
        // position channels translate, rotation channels turn, in the order listed
        Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
            const double value = values[joint.firstChannel + Eigen::Index(c)];
            const double angle = value * std::numbers::pi / 180.0;
            switch (joint.channels[c]) {
            case BvhChannel::Xposition: local.translation().x() += value; break;
            case BvhChannel::Yposition: local.translation().y() += value; break;
            case BvhChannel::Zposition: local.translation().z() += value; break;
            case BvhChannel::Xrotation: rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()); break;
            case BvhChannel::Yrotation: rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()); break;
            case BvhChannel::Zrotation: rotation = rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()); break;
            }
        }
        local.linear() = rotation;
        world[j] = joint.parent < 0 ? local : world[joint.parent] * local;
    }
    return world;
}

std::string_view toString(HumanPart part)
{
    switch (part) {
    case HumanPart::Hips: return "hips";
    case HumanPart::Head: return "head";
    case HumanPart::LeftHand: return "left_hand";
    case HumanPart::RightHand: return "right_hand";
    case HumanPart::LeftFoot: return "left_foot";
    case HumanPart::RightFoot: return "right_foot";
    }
    return "?";
}

const std::vector<HumanPart>& humanParts()
{
    static const std::vector<HumanPart> all = {HumanPart::Hips, HumanPart::Head, HumanPart::LeftHand, HumanPart::RightHand, HumanPart::LeftFoot,
                                               HumanPart::RightFoot};
    return all;
}

std::map<HumanPart, int> defaultBvhMapping(const BvhMotion& motion)
{
    // names in order of preference, lower case, without namespace prefix, '_' and ' ' removed
    static const std::map<HumanPart, std::vector<std::string>> names = {
        {HumanPart::Hips, {"hips", "hip", "pelvis", "root"}},
        {HumanPart::Head, {"head", "headtop", "skull"}},
        {HumanPart::LeftHand, {"lefthand", "lhand", "leftwrist", "lwrist", "handl", "lefthandend"}},
        {HumanPart::RightHand, {"righthand", "rhand", "rightwrist", "rwrist", "handr", "righthandend"}},
        {HumanPart::LeftFoot, {"leftfoot", "lfoot", "leftankle", "lankle", "footl"}},
        {HumanPart::RightFoot, {"rightfoot", "rfoot", "rightankle", "rankle", "footr"}},
    };
    auto normalised = [](const std::string& name) {
        std::string bare = name.substr(name.find_last_of(':') == std::string::npos ? 0 : name.find_last_of(':') + 1); // "mixamorig:Hips"
        std::string out;
        for (const char c : bare)
            if (c != '_' && c != ' ' && c != '-' && c != '.')
                out += char(std::tolower(static_cast<unsigned char>(c)));
        return out;
    };
    std::map<HumanPart, int> mapping;
    for (const auto& [part, candidates] : names)
        for (const std::string& candidate : candidates) {
            int found = -1;
            for (std::size_t j = 0; j < motion.joints.size() && found < 0; ++j)
                if (!motion.joints[j].endSite && normalised(motion.joints[j].name) == candidate)
                    found = int(j);
            if (found >= 0) {
                mapping[part] = found;
                break;
            }
        }
    // a skeleton whose root has another name: its root is the hips
    if (!mapping.count(HumanPart::Hips) && !motion.joints.empty())
        mapping[HumanPart::Hips] = 0;
    return mapping;
}

} // namespace marionette
