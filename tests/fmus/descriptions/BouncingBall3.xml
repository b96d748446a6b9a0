<?xml version="1.0" encoding="UTF-8"?>
<!-- BouncingBall3: h' = v, v' = -g, flight solved exactly; at h = 0: v = -e v;
     after a bounce with v < 1e-3 the ball rests (h = v = 0). With early return
     allowed, DoStep stops at each impact (lastSuccessfulTime = impact time).
     Source: src/models/BouncingBall.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="BouncingBall3"
  description="Bouncing ball with exact impact times and early return"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{f9ee89ab-4cdc-443c-9779-673d6d8f4317}">
  <CoSimulation
    modelIdentifier="BouncingBall3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="true"
    canReturnEarlyAfterIntermediateUpdate="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="h" valueReference="1" causality="output" variability="continuous" initial="exact" start="1" description="Height (state)"/>
    <Float64 name="v" valueReference="2" causality="output" variability="continuous" initial="exact" start="0" description="Velocity (state)"/>
    <Float64 name="g" valueReference="3" causality="parameter" variability="fixed" start="9.81" description="Gravity"/>
    <Float64 name="e" valueReference="4" causality="parameter" variability="fixed" start="0.7" description="Coefficient of restitution"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
