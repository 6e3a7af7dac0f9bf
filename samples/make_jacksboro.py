#!/usr/bin/env python3
"""Rebuilds samples/jacksboro_fault_dem.tif from Debian's python-matplotlib-data (public domain USGS
NED data; see samples/README.md). Needs python3-numpy and python3-gdal. Not run by the build."""
import numpy as np
from osgeo import gdal, osr

d = np.load('/usr/share/matplotlib/mpl-data/sample_data/jacksboro_fault_dem.npz')
z = d['elevation']
h, w = z.shape
ds = gdal.GetDriverByName('GTiff').Create('jacksboro_fault_dem.tif', w, h, 1, gdal.GDT_Int16,
                                          ['COMPRESS=DEFLATE', 'PREDICTOR=2'])
top = float(d['ymin'])  # the .npz names the northern edge "ymin"; row 0 is the northern row
ds.SetGeoTransform((float(d['xmin']), float(d['dx']), 0.0, top, 0.0, -float(d['dy'])))
srs = osr.SpatialReference()
srs.ImportFromEPSG(4269)  # NAD83 geographic, as USGS NED is distributed
ds.SetProjection(srs.ExportToWkt())
band = ds.GetRasterBand(1)
band.WriteArray(z)
band.SetDescription('elevation_m')
ds.SetMetadataItem('SOURCE', 'USGS National Elevation Dataset, Jacksboro Fault (TN), via matplotlib sample data')
ds = None
