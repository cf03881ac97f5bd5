<?xml version="1.0"?>
<!-- An excerpt of the CF area type table
     (https://cfconventions.org/Data/area-type-table/current/src/area-type-table.xml),
     a few of its ids, for cfchecks -a offline: the package writes no area_type
     variable or cell_methods "where", so the checker never looks one up. -->
<area_type_table>
  <version_number>excerpt</version_number>
  <date>2026-12-17</date>
  <entry id="bare_ground"/>
  <entry id="land"/>
  <entry id="sea"/>
  <entry id="vegetation"/>
</area_type_table>
