#pragma once
// The shipped sample projects (resources/projects/), built through the engine API: used by
// make_sample_projects to write the files and by tests that need a project without a file.
//
// Humanoid: anchor on a sole, top-priority pose pins on the soles, the centre of mass x/y over the
// support polygon at level 2, the hands at level 3, a posture task at the last level.

#include <marionette/bake.hpp>
#include <marionette/project.hpp>
#include <marionette/solver.hpp>
#include <marionette/urdf.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace marionette::samples {

struct Sample {
    std::shared_ptr<const Model> model;
    Project project;
};

inline std::shared_ptr<const Model> loadRobot(const std::string& path)
{
    auto loaded = loadUrdfFile(path);
    if (!loaded)
        throw std::runtime_error(loaded.error().message());
    return loaded->model;
}

inline Eigen::VectorXd withJoints(const Model& model, Eigen::VectorXd q, const std::vector<std::pair<const char*, double>>& named)
{
    for (const auto& [name, value] : named) {
        const int dof = model.findDof(name);
        if (dof < 0)
            throw std::runtime_error(std::string("no joint ") + name);
        q[dof] = value;
    }
    return q;
}

// standing with knees bent by `a` (hip pitch −a, knee 2a, ankle pitch −a), arms slightly out
inline Eigen::VectorXd kidStance(const Model& model, double a)
{
    return withJoints(model, Eigen::VectorXd::Zero(model.dofCount()),
                      {{"l_hip_pitch", -a}, {"l_knee", 2 * a}, {"l_ankle_pitch", -a}, {"r_hip_pitch", -a}, {"r_knee", 2 * a}, {"r_ankle_pitch", -a},
                       {"l_shoulder_roll", 0.15}, {"r_shoulder_roll", 0.15}, {"l_elbow", -0.4}, {"r_elbow", -0.4}});
}

inline Task poseTask(const Model& model, const char* id, const char* base, const char* link, int level)
{
    Task task;
    task.id = id;
    task.name = id;
    task.kind = TaskKind::Pose;
    task.level = level;
    task.base = model.findLink(base);
    task.link = model.findLink(link);
    return task;
}

inline Task positionTask(const Model& model, const char* id, const char* base, const char* link, int level)
{
    Task task = poseTask(model, id, base, link, level);
    task.kind = TaskKind::Position;
    return task;
}

inline Task comTask(const Model& model, const char* base, int level)
{
    Task task;
    task.id = "com";
    task.name = "centre of mass over the support";
    task.kind = TaskKind::CenterOfMass;
    task.level = level;
    task.base = model.findLink(base);
    task.linearAxes = AxisSelection::line(2); // x and y controlled, height free
    return task;
}

inline Task postureTask(const Eigen::VectorXd& rest, int level)
{
    Task task;
    task.id = "posture";
    task.name = "rest pose";
    task.kind = TaskKind::Posture;
    task.level = level;
    task.restPose = rest;
    return task;
}

// the stack's targets taken from configuration q
inline void captureTargets(const Model& model, TaskStack& stack, const Eigen::VectorXd& q)
{
    const auto targets = targetsAt(model, stack, q);
    for (Task& task : stack.tasks)
        if (const auto found = targets.find(task.id); found != targets.end())
            applyTarget(found->second, task);
}

inline void addFeet(Project& project)
{
    const std::vector<Eigen::Vector2d> sole = {{-0.08, -0.045}, {0.08, -0.045}, {0.08, 0.045}, {-0.08, 0.045}}; // the 0.16 × 0.09 m foot box
    project.contacts = {{"l_sole", sole}, {"r_sole", sole}};
    // the hip and thigh boxes overlap when the hip bends deeply (a squat): a coarse-geometry pair
    project.collision.pairs = {{"l_hip", "l_upper_leg", false}, {"r_hip", "r_upper_leg", false}};
}

// Where the centre of mass of the kid standing on both feet may be: the support polygon of the two
// foot boxes (soles 0.1 m apart) inset by 2 cm, as offsets from the point between the ankles (m,
// l_sole x/y), as the robot setup makes it.
inline std::vector<Eigen::Vector2d> bothFeetRegion()
{
    return {{-0.06, -0.075}, {0.06, -0.075}, {0.06, 0.075}, {-0.06, 0.075}};
}

inline std::vector<std::string> allTasks(const TaskStack& stack, std::initializer_list<const char*> except = {})
{
    std::vector<std::string> ids;
    for (const Task& task : stack.tasks) {
        bool skip = false;
        for (const char* e : except)
            skip = skip || task.id == e;
        if (!skip)
            ids.push_back(task.id);
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

// A key with targets (overriding the stack's captured ones) whose q is solved from `seed`.
inline Keyframe solvedKey(Solver& solver, const Project& project, double time, const std::map<std::string, TaskTarget>& targets,
                          const std::vector<std::string>& active, Interpolation kind, const Eigen::VectorXd& seed)
{
    Keyframe key;
    key.time = time;
    key.targets = targets;
    key.activeTasks = active;
    key.interpolation = kind;
    key.space = InterpolationSpace::Task;
    TaskStack stack = project.stack.stack;
    for (Task& task : stack.tasks) {
        task.enabled = task.kind == TaskKind::LoopClosure || std::binary_search(active.begin(), active.end(), task.id);
        if (const auto found = targets.find(task.id); found != targets.end())
            applyTarget(found->second, task);
    }
    auto solved = solver.solve(stack, seed, project.stack.options);
    if (!solved)
        throw std::runtime_error(solved.error().message());
    key.q = solved->q;
    return key;
}

inline void numberKeys(Clip& clip)
{
    for (std::size_t i = 0; i < clip.keyframes.size(); ++i)
        clip.keyframes[i].id = "k" + std::to_string(i + 1);
}

inline Project startProject(const Model& model, const std::string& urdf, const std::string& projectPath, const char* anchor)
{
    auto project = newProject(model, urdf, projectPath);
    if (!project)
        throw std::runtime_error(project.error().message());
    project->generator = "marionette make_sample_projects";
    project->anchorLink = anchor;
    project->editor = {{"camera", {{"target_m", {0.0, 0.0, 0.2}}, {"distance_m", 1.2}, {"yaw_deg", 30.0}, {"pitch_deg", 20.0}}},
                       {"selection", nlohmann::json::array()}};
    return std::move(project.value());
}

// The humanoid on both feet, anchored on the left sole, waving with the right hand (task space).
inline Sample kidWave(const std::string& robotsDir, const std::string& projectPath)
{
    const std::string urdf = robotsDir + "/kid/kid.urdf";
    Sample sample{loadRobot(urdf), {}};
    const Model& model = *sample.model;
    Project& project = sample.project = startProject(model, urdf, projectPath, "l_sole");
    addFeet(project);
    const Eigen::VectorXd stance = kidStance(model, 0.25);
    TaskStack& stack = project.stack.stack;
    stack.tasks = {poseTask(model, "pin_r_sole", "l_sole", "r_sole", 1), comTask(model, "l_sole", 2),
                   positionTask(model, "l_hand", "torso", "l_hand", 3), positionTask(model, "r_hand", "torso", "r_hand", 3), postureTask(stance, 4)};
    captureTargets(model, stack, stance);
    Task& com = *stack.find("com");
    com.targetPosition.x() = 0.0;   // over the ankles
    com.targetPosition.y() = -0.05; // between the feet
    com.region = bothFeetRegion();

    // the hand's targets come from arm poses, so that each is reachable
    auto hand = [&](double pitch, double roll, double elbow) {
        const Eigen::VectorXd q = withJoints(model, stance, {{"r_shoulder_pitch", pitch}, {"r_shoulder_roll", roll}, {"r_elbow", elbow}});
        return targetsAt(model, stack, q).at("r_hand");
    };
    Solver solver(sample.model);
    Clip clip;
    clip.id = "wave";
    clip.name = "wave";
    clip.duration = 7.2;
    const auto active = allTasks(stack);
    // raise the arm forward and up (away from the shoulder's pitch/roll gimbal), wave, lower it
    const std::vector<std::pair<double, TaskTarget>> keys = {{0.0, hand(0.0, 0.15, -0.4)},  {1.2, hand(-1.0, 0.3, -0.6)},
                                                             {2.2, hand(-2.0, 0.4, -1.0)},  {2.9, hand(-2.0, 0.15, -0.6)},
                                                             {3.6, hand(-2.0, 0.6, -1.4)},  {4.3, hand(-2.0, 0.15, -0.6)},
                                                             {5.0, hand(-2.0, 0.4, -1.0)},  {6.0, hand(-1.0, 0.3, -0.6)},
                                                             {7.2, hand(0.0, 0.15, -0.4)}};
    Eigen::VectorXd seed = stance;
    for (const auto& [time, target] : keys) {
        clip.keyframes.push_back(solvedKey(solver, project, time, {{"r_hand", target}}, active, Interpolation::Smooth, seed));
        seed = clip.keyframes.back().q;
    }
    numberKeys(clip);
    project.clips.push_back(clip);
    return sample;
}

// A squat on both feet, in joint space with minimum-jerk segments.
inline Sample kidSquat(const std::string& robotsDir, const std::string& projectPath)
{
    const std::string urdf = robotsDir + "/kid/kid.urdf";
    Sample sample{loadRobot(urdf), {}};
    const Model& model = *sample.model;
    Project& project = sample.project = startProject(model, urdf, projectPath, "l_sole");
    addFeet(project);
    const Eigen::VectorXd stance = kidStance(model, 0.2);
    TaskStack& stack = project.stack.stack;
    stack.tasks = {poseTask(model, "pin_r_sole", "l_sole", "r_sole", 1), comTask(model, "l_sole", 2),
                   positionTask(model, "l_hand", "torso", "l_hand", 3), positionTask(model, "r_hand", "torso", "r_hand", 3), postureTask(stance, 4)};
    captureTargets(model, stack, stance);
    Clip clip;
    clip.id = "squat";
    clip.name = "squat";
    clip.duration = 6.0;
    const double depths[] = {0.2, 0.8, 0.2, 0.8, 0.2};
    for (int i = 0; i < 5; ++i) {
        Keyframe key;
        key.time = 1.5 * i;
        key.q = kidStance(model, depths[i]);
        key.targets = targetsAt(model, stack, key.q);
        key.targets.erase("posture");
        key.activeTasks = allTasks(stack);
        key.interpolation = Interpolation::MinimumJerk;
        key.space = InterpolationSpace::Joint;
        clip.keyframes.push_back(key);
    }
    numberKeys(clip);
    project.clips.push_back(clip);
    return sample;
}

// A kick with the left foot while standing on the right one, the centre of mass over the right
// sole; 10 s, every frame re-solved (the bake benchmark).
inline Sample kidKick(const std::string& robotsDir, const std::string& projectPath)
{
    const std::string urdf = robotsDir + "/kid/kid.urdf";
    Sample sample{loadRobot(urdf), {}};
    const Model& model = *sample.model;
    Project& project = sample.project = startProject(model, urdf, projectPath, "r_sole");
    addFeet(project);
    const Eigen::VectorXd stance = kidStance(model, 0.25);
    TaskStack& stack = project.stack.stack;
    stack.tasks = {poseTask(model, "pin_l_sole", "r_sole", "l_sole", 1), comTask(model, "r_sole", 2),
                   poseTask(model, "l_foot", "r_sole", "l_sole", 3),     positionTask(model, "l_hand", "torso", "l_hand", 3),
                   positionTask(model, "r_hand", "torso", "r_hand", 3),  postureTask(stance, 4)};
    captureTargets(model, stack, stance);
    TaskTarget comMiddle = targetOf(*stack.find("com"));
    comMiddle.position.x() = 0.0;
    comMiddle.position.y() = 0.05;
    TaskTarget comRight = comMiddle;
    comRight.position.y() = 0.0;
    stack.find("com")->targetPosition = comMiddle.position;
    const TaskTarget ground = targetOf(*stack.find("l_foot"));
    TaskTarget raised = ground, kicked = ground;
    raised.position.z() += 0.04;
    kicked.position += Eigen::Vector3d(0.08, 0.0, 0.05);

    Solver solver(sample.model);
    Clip clip;
    clip.id = "kick";
    clip.name = "kick";
    clip.duration = 10.0;
    const auto both = allTasks(stack, {"l_foot"});
    const auto single = allTasks(stack, {"pin_l_sole"});
    struct Step {
        double time;
        TaskTarget com, foot;
        const std::vector<std::string>* active;
    };
    const std::vector<Step> steps = {{0.0, comMiddle, ground, &both},  {1.5, comRight, ground, &both},   {2.0, comRight, ground, &single},
                                     {3.0, comRight, raised, &single}, {3.8, comRight, kicked, &single}, {4.6, comRight, raised, &single},
                                     {5.6, comRight, ground, &single}, {6.0, comRight, ground, &both},   {7.5, comMiddle, ground, &both},
                                     {10.0, comMiddle, ground, &both}};
    Eigen::VectorXd seed = stance;
    for (const Step& step : steps) {
        clip.keyframes.push_back(solvedKey(solver, project, step.time, {{"com", step.com}, {"l_foot", step.foot}, {"pin_l_sole", ground}},
                                           *step.active, Interpolation::MinimumJerk, seed));
        seed = clip.keyframes.back().q;
    }
    numberKeys(clip);
    project.clips.push_back(clip);
    return sample;
}

// The 7-DoF arm's tool drawing a 0.2 m square around the ready pose's tool point, pointing down.
inline Sample arm7Square(const std::string& robotsDir, const std::string& projectPath)
{
    const std::string urdf = robotsDir + "/arm7/arm7.urdf";
    Sample sample{loadRobot(urdf), {}};
    const Model& model = *sample.model;
    Project& project = sample.project = startProject(model, urdf, projectPath, "base_link");
    const Eigen::VectorXd ready = withJoints(model, Eigen::VectorXd::Zero(model.dofCount()), {{"joint2", 0.3}, {"joint4", -2.0}, {"joint6", 0.84}});
    TaskStack& stack = project.stack.stack;
    stack.tasks = {poseTask(model, "tool", "base_link", "tool0", 1), postureTask(ready, 2)};
    captureTargets(model, stack, ready);
    const TaskTarget centre = targetOf(*stack.find("tool"));
    auto corner = [&](double dx, double dy) {
        TaskTarget t = centre;
        t.position += Eigen::Vector3d(dx, dy, 0.0);
        return t;
    };
    Solver solver(sample.model);
    Clip clip;
    clip.id = "square";
    clip.name = "square";
    clip.duration = 11.0;
    const auto active = allTasks(stack);
    const std::vector<std::pair<double, TaskTarget>> keys = {{0.0, centre},           {1.5, corner(0.1, 0.1)},  {3.5, corner(0.1, -0.1)},
                                                             {5.5, corner(-0.1, -0.1)}, {7.5, corner(-0.1, 0.1)}, {9.5, corner(0.1, 0.1)},
                                                             {11.0, centre}};
    Eigen::VectorXd seed = ready;
    for (const auto& [time, target] : keys) {
        clip.keyframes.push_back(solvedKey(solver, project, time, {{"tool", target}}, active, Interpolation::MinimumJerk, seed));
        seed = clip.keyframes.back().q;
    }
    numberKeys(clip);
    project.clips.push_back(clip);
    return sample;
}

// The humanoid on both feet hugging: both hands come round in front of the chest, close to the
// body without touching it (checked free of self-collisions), hold, and go back (task space).
struct HugPose {
    double pitch, roll, elbow; // shoulder pitch and roll, elbow (rad), the same on both sides
};
inline constexpr HugPose hugPose{-1.2, -0.08, -2.2};

inline Sample kidHug(const std::string& robotsDir, const std::string& projectPath)
{
    const std::string urdf = robotsDir + "/kid/kid.urdf";
    Sample sample{loadRobot(urdf), {}};
    const Model& model = *sample.model;
    Project& project = sample.project = startProject(model, urdf, projectPath, "l_sole");
    addFeet(project);
    project.collision.margin = 0.01;
    const Eigen::VectorXd stance = kidStance(model, 0.25);
    TaskStack& stack = project.stack.stack;
    stack.tasks = {poseTask(model, "pin_r_sole", "l_sole", "r_sole", 1), comTask(model, "l_sole", 2),
                   positionTask(model, "l_hand", "torso", "l_hand", 3), positionTask(model, "r_hand", "torso", "r_hand", 3), postureTask(stance, 4)};
    captureTargets(model, stack, stance);
    Task& com = *stack.find("com");
    com.targetPosition.x() = 0.0;
    com.targetPosition.y() = -0.05;
    com.region = bothFeetRegion();
    // both hands' targets from mirrored arm poses, so that each is reachable
    auto hands = [&](double pitch, double roll, double elbow) {
        const Eigen::VectorXd q = withJoints(model, stance, {{"l_shoulder_pitch", pitch}, {"l_shoulder_roll", roll}, {"l_elbow", elbow},
                                                             {"r_shoulder_pitch", pitch}, {"r_shoulder_roll", roll}, {"r_elbow", elbow}});
        const auto targets = targetsAt(model, stack, q);
        return std::map<std::string, TaskTarget>{{"l_hand", targets.at("l_hand")}, {"r_hand", targets.at("r_hand")}};
    };
    Solver solver(sample.model);
    Clip clip;
    clip.id = "hug";
    clip.name = "hug";
    clip.duration = 6.0;
    const auto active = allTasks(stack);
    const std::vector<std::pair<double, std::map<std::string, TaskTarget>>> keys = {
        {0.0, hands(0.0, 0.15, -0.4)},
        {1.5, hands(hugPose.pitch * 0.6, 0.1, hugPose.elbow * 0.6)},
        {2.5, hands(hugPose.pitch, hugPose.roll, hugPose.elbow)},
        {3.5, hands(hugPose.pitch, hugPose.roll, hugPose.elbow)},
        {6.0, hands(0.0, 0.15, -0.4)}};
    Eigen::VectorXd seed = stance;
    for (const auto& [time, targets] : keys) {
        clip.keyframes.push_back(solvedKey(solver, project, time, targets, active, Interpolation::MinimumJerk, seed));
        seed = clip.keyframes.back().q;
    }
    numberKeys(clip);
    project.clips.push_back(clip);
    return sample;
}

} // namespace marionette::samples
