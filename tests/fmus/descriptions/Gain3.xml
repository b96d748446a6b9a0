<?xml version="1.0" encoding="UTF-8"?>
<!-- Gain3: y = k u + c, direct feedthrough (y is valid right after setting u);
     k and c are tunable. Source: src/models/Gain.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Gain3"
  description="Direct feedthrough y = k u + c"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{09c87438-eff0-41b5-bd9a-55a20dc7d463}">
  <CoSimulation
    modelIdentifier="Gain3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="0" description="Input"/>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous" initial="calculated" description="y = k u + c"/>
    <Float64 name="k" valueReference="3" causality="parameter" variability="tunable" start="2" description="Gain"/>
    <Float64 name="c" valueReference="4" causality="parameter" variability="tunable" start="0.5" description="Offset"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="2" dependencies="1 3 4"/>
  </ModelStructure>
</fmiModelDescription>
