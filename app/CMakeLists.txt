# app: the application around the co-simulation library, one folder and one
# target per concern. Dependencies point one way (README's layout table); each
# target links only what it may use, so a wrong-way include does not compile:
#   scenario <- output <- sweep, dem, paper <- cli (the burrow executable)
#   scenario <- target (steering to a target: plan def, closed loop) <- cli
#   dem <- demcouple (the robot in a DEM bed; its bed process burrow-dem-bed) <- cli
# Each folder's include/ holds the headers other app targets may use; headers
# beside the sources (*_internal.h) are private to the folder.
add_subdirectory(scenario)
add_subdirectory(output)
add_subdirectory(target)
add_subdirectory(sweep)
add_subdirectory(dem)
add_subdirectory(demcouple)
add_subdirectory(paper)
add_subdirectory(cli)
# the DEM bed process, for the tests
set(BW_HAVE_DEM_BED ${BW_HAVE_DEM_BED} PARENT_SCOPE)
set(BW_DEM_BED ${BW_DEM_BED} PARENT_SCOPE)
