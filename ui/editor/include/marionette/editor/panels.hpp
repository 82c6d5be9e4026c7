#pragma once
// The editor's dock panels, one header each. Each shows the document and edits it through the
// document's edit functions; none keeps state of its own beyond what is on screen.

#include "marionette/editor/jointpanel.hpp"
#include "marionette/editor/propertiespanel.hpp"
#include "marionette/editor/robottree.hpp"
#include "marionette/editor/solverpanel.hpp"
#include "marionette/editor/taskpanel.hpp"
