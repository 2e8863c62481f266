# The plotting package (docs/figures.md): pure Python, run by the system
# interpreter as `python3 -m rendezvous_plot DIR` with PYTHONPATH set to
# ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/rendezvous/python.
set(RENDEZVOUS_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/rendezvous/python CACHE STRING
    "Install folder (relative to the prefix) of the rendezvous_plot package")
install(DIRECTORY rendezvous_plot
        DESTINATION ${RENDEZVOUS_PYTHON_INSTALL_DIR}
        COMPONENT plot
        FILES_MATCHING PATTERN "*.py"
        PATTERN "__pycache__" EXCLUDE)
