#pragma once
// Onion skinning: the ghost poses around the current time and an effector's path over the clip,
// computed from the document apart from any widget. Poses come from the clip evaluator: the
// background bake's frame when one is current (evaluateClip made it), else evaluateClip without a
// solver, which gives the joint-space interpolation (the frame's seed) for task-space frames.

#include "marionette/editor/viewport.hpp"

#include <marionette/bake.hpp>

#include <vector>

namespace marionette::editor {

class Document;

enum class OnionSkinMode { Off, Keys, Frames };

// Ghosts for `clip` (the document's current clip) at the document's current time: the keys just
// before and after it (Keys), or `frames` timeline frames each side (Frames). `baked` may be null.
std::vector<Ghost> onionSkinGhosts(const Document& document, const Clip& clip, const BakedClip* baked, OnionSkinMode mode, int frames);

// The world path (m) of `link`'s effector point over the whole clip.
Path effectorPath(const Document& document, const Clip& clip, const BakedClip* baked, int link);

} // namespace marionette::editor
