<?xml version="1.0" encoding="UTF-8"?>
<!-- Failer3: x = time; the step that reaches t_fail logs "Failer3: simulated
     failure at t=..." (category logStatusError) and returns fmi3Error, or
     fmi3Fatal when fatal = true. Source: src/models/Failer.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Failer3"
  description="Fails (fmi3Error or fmi3Fatal) at t_fail"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{8bd9660f-832d-4f4e-9182-3e9ca8dd385e}">
  <CoSimulation
    modelIdentifier="Failer3"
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
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="x = time"/>
    <Float64 name="t_fail" valueReference="2" causality="parameter" variability="fixed" start="0.5" description="Time of the simulated failure"/>
    <Boolean name="fatal" valueReference="3" causality="parameter" variability="fixed" start="false" description="Fail with fmi3Fatal instead of fmi3Error"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
