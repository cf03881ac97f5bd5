<?xml version="1.0"?>
<!-- An excerpt of the CF standardized region list
     (https://cfconventions.org/Data/standardized-region-list/standardized-region-list.xml),
     a few of its ids, for cfchecks -r offline: the package writes no region
     variable, so the checker never looks one up. -->
<standardized_region_list>
  <version_number>excerpt</version_number>
  <date>2026-12-17</date>
  <entry id="global"/>
  <entry id="global_land"/>
  <entry id="global_ocean"/>
</standardized_region_list>
