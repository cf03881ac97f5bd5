"""Reading and writing: fields as xarray Datasets, NetCDF output, PNG maps.

* :mod:`~landlab_subsidence.io.recorder`: fields at node as a Dataset
  (:func:`grid_to_dataset`), back to a grid (:func:`dataset_to_grid`), and
  :class:`SubsidenceRecorder` for a time series;
* :mod:`~landlab_subsidence.io.netcdf`: the frames a scenario run records
  and :class:`NetCDFAppender`, which appends them to a file that stays
  readable if the run stops half-way, with the state to resume it from;
* :mod:`~landlab_subsidence.io.plans`: mine plans drawn in a GIS
  (:func:`read_plan`: GeoJSON, GeoPackage, shapefile...), in the grid's CRS.
"""

from landlab_subsidence.io.netcdf import NetCDFAppender
from landlab_subsidence.io.netcdf import output_frame
from landlab_subsidence.io.recorder import SubsidenceRecorder
from landlab_subsidence.io.recorder import dataset_to_grid
from landlab_subsidence.io.recorder import grid_to_dataset

__all__ = [
    "NetCDFAppender",
    "SubsidenceRecorder",
    "dataset_to_grid",
    "grid_to_dataset",
    "output_frame",
]
