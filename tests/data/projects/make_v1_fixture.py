#!/usr/bin/env python3
"""Writes kid_squat_v1.marionette: the shipped squat as format version 1 wrote it (clip "fps" and
"length", keyframe "time", "cubic" interpolation, view state at the top level), for the migration
test. Run from the repository root after regenerating the sample projects."""
import json

d = json.load(open('resources/projects/kid_squat.marionette'))
d['format_version'] = 1
d['robot']['urdf'] = '../../../robots/kid/kid.urdf'
d['generator'] = 'marionette 0.0 (format 1)'
for c in d['clips']:
    c['fps'] = c.pop('frame_rate_hz')
    c['length'] = c.pop('duration_s')
    for i, k in enumerate(c['keyframes']):
        k['time'] = k.pop('time_s')
        if i == 1:
            k['interpolation'] = 'cubic'
editor = d.pop('editor')
d['camera'] = editor['camera']
d['selection'] = editor['selection']
open('tests/data/projects/kid_squat_v1.marionette', 'w').write(json.dumps(d, indent=2, sort_keys=True) + "\n")
