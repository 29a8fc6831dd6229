"""The FARSA workbench in the browser (`python -m farsa.gui RUN`): live.py steps a trial,
scene.py draws the world, network_view.py the controller, app.py builds the page with viser."""
