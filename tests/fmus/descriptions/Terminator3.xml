<?xml version="1.0" encoding="UTF-8"?>
<!-- Terminator3: x = time; the step that reaches t_end stops there and returns
     fmi3OK with terminateSimulation = true, earlyReturn = false and
     lastSuccessfulTime = t_end; later DoStep calls return fmi3Error.
     Source: src/models/Terminator.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Terminator3"
  description="Requests the end of the simulation at t_end"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{03209ae2-9ae1-4d0a-9dd5-f9a975d3886b}">
  <CoSimulation
    modelIdentifier="Terminator3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.05"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="x = time"/>
    <Float64 name="t_end" valueReference="2" causality="parameter" variability="fixed" start="0.35" description="Time at which the FMU terminates the simulation"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
