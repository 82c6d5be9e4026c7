<?xml version="1.0" encoding="UTF-8"?>
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-marionette-project">
    <comment>Marionette motion project</comment>
    <sub-class-of type="application/json"/>
    <glob pattern="*.marionette"/>
    <icon name="io.github.marionette"/>
  </mime-type>
</mime-info>
